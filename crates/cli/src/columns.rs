//! The columns of a run's state, line or plane: `solution.csv`, the snapshots, the VTU files.

use crate::stepper::{Points, Stepper};
use crate::table::Table;
use wbsph::real::Real;

/// The solution CSV's header on the line.
pub const SOLUTION_HEADER: [&str; 6] = ["x", "z", "h", "u", "q", "H"];

/// The solution CSV's header in the plane.
pub const PLANAR_SOLUTION_HEADER: [&str; 9] = ["x", "y", "z", "h", "u", "v", "qx", "qy", "H"];

/// The header of a run's solution rows.
pub fn solution_header<T: Real>(sim: &dyn Stepper<T>) -> &'static [&'static str] {
    match sim.state().points {
        Points::Line(_) => &SOLUTION_HEADER,
        Points::Plane(_) => &PLANAR_SOLUTION_HEADER,
    }
}

/// Rows of the current state, every digit (each field its value's `to_string`): x, z, h,
/// u, q, H on the line; x, y, z, h, u, v, q_x, q_y, H in the plane.
pub fn solution_rows<T: Real>(sim: &dyn Stepper<T>) -> Table {
    let state = sim.state();
    let velocity = sim.velocity();
    let (h, z) = (state.depth, state.bottom);
    let mut rows = Table::with_capacity(solution_header(sim).len(), h.len());
    for i in 0..h.len() {
        match state.points {
            Points::Line(x) => rows.push(&x[i]),
            Points::Plane(p) => {
                rows.push(&p[i].x);
                rows.push(&p[i].y);
            }
        }
        rows.push(&z[i]);
        rows.push(&h[i]);
        for u in velocity.iter() {
            rows.push(&u[i]);
        }
        for q in state.discharge.iter() {
            rows.push(&q[i]);
        }
        rows.push(&(h[i].clone() + &z[i]));
    }
    rows
}

/// One VTU file (ASCII, points as vertices) of the real particles' state; with `wet_dry`
/// (a scheme that takes dry particles) also `wet`, 1 where h > 0 and 0 where h = 0; with
/// `lengths` (a graded cloud's ℓ_i, as text) also `smoothing_length`.
pub fn vtu_bytes(rows: &Table, wet_dry: bool, lengths: Option<&[String]>) -> Vec<u8> {
    let n = rows.len();
    let mut s = String::new();
    s.push_str("<?xml version=\"1.0\"?>\n<VTKFile type=\"UnstructuredGrid\" version=\"0.1\" byte_order=\"LittleEndian\">\n<UnstructuredGrid>\n");
    s.push_str(&format!("<Piece NumberOfPoints=\"{n}\" NumberOfCells=\"{n}\">\n<PointData Scalars=\"h\" Vectors=\"velocity\">\n"));
    let column = |name: &str, k: usize| {
        let values: Vec<&str> = rows.iter().map(|r| r.get(k)).collect();
        format!(
            "<DataArray type=\"Float64\" Name=\"{name}\" format=\"ascii\">{}</DataArray>\n",
            values.join(" ")
        )
    };
    for (name, k) in [("z", 2), ("h", 3), ("H", 8)] {
        s.push_str(&column(name, k));
    }
    if wet_dry {
        // solution_rows writes an exact zero depth as `0`.
        let wet: Vec<&str> = rows
            .iter()
            .map(|r| if r.get(3) == "0" { "0" } else { "1" })
            .collect();
        s.push_str(&format!(
            "<DataArray type=\"UInt8\" Name=\"wet\" format=\"ascii\">{}</DataArray>\n",
            wet.join(" ")
        ));
    }
    if let Some(lengths) = lengths {
        s.push_str(&format!(
            "<DataArray type=\"Float64\" Name=\"smoothing_length\" format=\"ascii\">{}</DataArray>\n",
            lengths.join(" ")
        ));
    }
    for (name, a, b) in [("velocity", 4, 5), ("discharge", 6, 7)] {
        let values: Vec<String> = rows
            .iter()
            .map(|r| format!("{} {} 0", r.get(a), r.get(b)))
            .collect();
        s.push_str(&format!("<DataArray type=\"Float64\" Name=\"{name}\" NumberOfComponents=\"3\" format=\"ascii\">{}</DataArray>\n", values.join(" ")));
    }
    s.push_str("</PointData>\n<Points>\n");
    let points: Vec<String> = rows
        .iter()
        .map(|r| format!("{} {} 0", r.get(0), r.get(1)))
        .collect();
    s.push_str(&format!("<DataArray type=\"Float64\" NumberOfComponents=\"3\" format=\"ascii\">{}</DataArray>\n</Points>\n<Cells>\n", points.join(" ")));
    let ids: Vec<String> = (0..n).map(|i| i.to_string()).collect();
    let offsets: Vec<String> = (1..=n).map(|i| i.to_string()).collect();
    s.push_str(&format!(
        "<DataArray type=\"Int64\" Name=\"connectivity\" format=\"ascii\">{}</DataArray>\n",
        ids.join(" ")
    ));
    s.push_str(&format!(
        "<DataArray type=\"Int64\" Name=\"offsets\" format=\"ascii\">{}</DataArray>\n",
        offsets.join(" ")
    ));
    s.push_str(&format!(
        "<DataArray type=\"UInt8\" Name=\"types\" format=\"ascii\">{}</DataArray>\n",
        vec!["1"; n].join(" ")
    ));
    s.push_str("</Cells>\n</Piece>\n</UnstructuredGrid>\n</VTKFile>\n");
    s.into_bytes()
}
