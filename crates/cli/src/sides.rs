//! The sides of a planar run as the user gives them: `--side AXIS=KIND` sets an axis's kind
//! (`x=open`, `y=walls`, `x=periodic`), `--side AXIS-SIDE=CONDITION` a condition on one side
//! of an open axis (`x-lower=level:wave.csv`, `x-upper=transmissive`, `x-lower=inflow:0.5`,
//! `x-upper=outflow:2`, `x-lower=level:0.32`). A value is a decimal (a constant, parsed at
//! the run's precision) or a CSV file `t,level` / `t,discharge` (a time series, linear
//! between rows). A condition opens its axis; the other side of an axis with one condition
//! is transmissive. A planar case file's `[sides]` becomes the same words.

use crate::case_file::{read_table, SeriesSource};
use crate::error::CliError;
use std::path::Path;
use wbsph::real::Real;
use wbsph::sph::plane::AxisBoundary;
use wbsph::swe::Boundary;

/// The side kinds and conditions a run gives, at precision `T`.
#[derive(Debug, Clone, PartialEq)]
pub struct PlanarSides<T> {
    /// Per axis (x, y): the kind given or implied by a condition; `None`: the case's.
    pub kinds: [Option<AxisBoundary>; 2],
    /// Per axis: the (lower, upper) conditions, where either was given.
    pub conditions: [Option<[Boundary<T>; 2]>; 2],
}

impl<T: Real> PlanarSides<T> {
    /// The conditions as (axis, lower, upper), for
    /// [`PlanarSpec::sides`](wbsph::swe::PlanarSpec::sides).
    pub fn side_conditions(&self) -> Vec<(usize, Boundary<T>, Boundary<T>)> {
        (self.conditions.iter().enumerate())
            .filter_map(|(axis, c)| {
                c.as_ref()
                    .map(|[lower, upper]| (axis, lower.clone(), upper.clone()))
            })
            .collect()
    }
}

/// Parses `specs` (the words of `--side`, in order; a later word on the same axis or side
/// wins) at precision `T`, reading the series files. Errors name the word and what is wrong.
pub fn parse_sides<T: Real>(specs: &[String]) -> Result<PlanarSides<T>, CliError> {
    // Each axis's kind as given, with the word that gave it (for a condition on walls).
    let mut kinds: [Option<(AxisBoundary, &str)>; 2] = [None, None];
    let mut given: [[Option<Boundary<T>>; 2]; 2] = Default::default();
    for spec in specs {
        let fail = |reason: String| CliError::option("side", spec, &reason);
        let (key, value) = spec.split_once('=').ok_or_else(|| {
            fail(
                "expected AXIS=KIND (x=open) or AXIS-SIDE=CONDITION (x-lower=level:wave.csv)"
                    .to_owned(),
            )
        })?;
        let (axis_name, side) = match key.split_once('-') {
            Some((axis, side)) => (axis, Some(side)),
            None => (key, None),
        };
        let axis = match axis_name {
            "x" => 0,
            "y" => 1,
            other => return Err(fail(format!("axis `{other}`: expected x or y"))),
        };
        match side {
            None => {
                let kind = match value {
                    "walls" | "wall" => AxisBoundary::Walls,
                    "open" => AxisBoundary::Open,
                    "periodic" => AxisBoundary::Periodic,
                    other => {
                        return Err(fail(format!(
                            "kind `{other}`: expected walls, open or periodic"
                        )))
                    }
                };
                kinds[axis] = Some((kind, spec));
            }
            Some(side) => {
                let index = match side {
                    "lower" => 0,
                    "upper" => 1,
                    other => return Err(fail(format!("side `{other}`: expected lower or upper"))),
                };
                given[axis][index] = Some(condition::<T>(value).map_err(fail)?);
            }
        }
    }
    let mut conditions: [Option<[Boundary<T>; 2]>; 2] = [None, None];
    for axis in 0..2 {
        if given[axis].iter().all(Option::is_none) {
            continue;
        }
        match kinds[axis] {
            Some((AxisBoundary::Open, _)) => {}
            None => kinds[axis] = Some((AxisBoundary::Open, "")),
            Some((kind, word)) => {
                return Err(CliError::option(
                    "side",
                    word,
                    &format!(
                        "a side condition on {} needs an open axis, not {}",
                        ["x", "y"][axis],
                        kind.name()
                    ),
                ))
            }
        }
        let [lower, upper] = core::mem::take(&mut given[axis]);
        conditions[axis] = Some([
            lower.unwrap_or(Boundary::Transmissive),
            upper.unwrap_or(Boundary::Transmissive),
        ]);
    }
    Ok(PlanarSides {
        kinds: kinds.map(|k| k.map(|(kind, _)| kind)),
        conditions,
    })
}

/// One side's condition: `transmissive`, `inflow:V`, `outflow:V` or `level:V`, V a decimal
/// or a series file (not for an outflow, whose depth is constant: use a level).
fn condition<T: Real>(text: &str) -> Result<Boundary<T>, String> {
    let (kind, value) = match text.split_once(':') {
        Some((kind, value)) => (kind, Some(value)),
        None => (text, None),
    };
    let constant = |v: &str| T::parse_decimal(v).ok();
    let series = |file: &str, column: &str| -> Result<wbsph::swe::TimeSeries<T>, String> {
        let table = read_table(Path::new(file), &["t", column]).map_err(|e| e.to_string())?;
        SeriesSource::Table(table).at()
    };
    Ok(match (kind, value) {
        ("transmissive", None) => Boundary::Transmissive,
        ("inflow", Some(v)) => match constant(v) {
            Some(discharge) => Boundary::Inflow { discharge },
            None => Boundary::Hydrograph {
                discharge: series(v, "discharge")?,
            },
        },
        ("outflow", Some(v)) => Boundary::Outflow {
            depth: constant(v).ok_or_else(|| {
                format!("outflow depth `{v}` is not a decimal (a level series takes a file: level:FILE)")
            })?,
        },
        ("level", Some(v)) => Boundary::Level {
            level: match constant(v) {
                Some(level) => wbsph::swe::TimeSeries::constant(level).map_err(|e| e.to_string())?,
                None => series(v, "level")?,
            },
        },
        ("inflow" | "outflow" | "level", None) => {
            return Err(format!("{kind} needs a value: {kind}:VALUE or {kind}:FILE"))
        }
        (other, _) => {
            return Err(format!(
                "condition `{other}`: expected transmissive, inflow:Q|FILE, outflow:H or level:L|FILE"
            ))
        }
    })
}
