//! Terrain from a raster: the Esri ASCII grid (`.asc`) parsed at the run's precision, or a
//! GeoTIFF (`.tif`, [`TerrainGrid::from_geotiff`]), and its bilinear interpolation to the
//! particles, in the run's float type.
//!
//! The grid's values sit at the centres of its cells (the Esri convention: `xllcorner` is
//! the outer corner of the south-west cell, `xllcenter` its centre); between four centres Z
//! is bilinear, and within half a cell of the grid's edge it is continued from the edge's
//! values (constant across the half cell), so the bottom is defined on the grid's whole
//! extent and nowhere else.

use nalgebra::Vector2;
use thiserror::Error;
use wbsph_real::Real;

mod geotiff;

/// A bottom on a regular grid: `ncols × nrows` cell values (south row first), the centre of
/// the south-west cell and the spacings. Missing cells (`NODATA_value`) are `None`.
#[derive(Debug, Clone, PartialEq)]
pub struct TerrainGrid<T> {
    ncols: usize,
    nrows: usize,
    /// Centre of the south-west cell.
    origin: [T; 2],
    /// Δx, Δy.
    spacing: [T; 2],
    /// Row-major from the south: `values[row * ncols + column]`.
    values: Vec<Option<T>>,
}

/// What is wrong with a grid file or with its use. Rows and columns are counted as in the
/// file: from 1, rows from the north (the file's first row of values).
#[derive(Debug, Clone, PartialEq, Eq, Error)]
pub enum TerrainError {
    /// A header line is malformed, a key is unknown, repeated or missing.
    #[error("line {line}: {reason}")]
    Header {
        /// Line of the file (from 1).
        line: usize,
        /// What is wrong.
        reason: String,
    },
    /// A header value is not what its key needs.
    #[error("line {line}: {key} = `{value}`: {reason}")]
    HeaderValue {
        /// Line of the file.
        line: usize,
        /// The key as written.
        key: String,
        /// The value as written.
        value: String,
        /// What it must be.
        reason: &'static str,
    },
    /// A cell value is not a finite decimal number.
    #[error("line {line}, row {row}, column {column}: `{value}` is not a finite number")]
    Value {
        /// Line of the file.
        line: usize,
        /// Row from the north (from 1).
        row: usize,
        /// Column from the west (from 1).
        column: usize,
        /// The text.
        value: String,
    },
    /// The number of values does not match ncols × nrows.
    #[error("{found} values for ncols × nrows = {ncols} × {nrows} = {expected}")]
    Size {
        /// Values in the file.
        found: usize,
        /// ncols.
        ncols: usize,
        /// nrows.
        nrows: usize,
        /// Their product.
        expected: usize,
    },
    /// A point outside the grid's extent.
    #[error("({x}, {y}) is outside the grid's extent [{x0}, {x1}] × [{y0}, {y1}]")]
    Outside {
        /// The point.
        x: String,
        /// The point.
        y: String,
        /// The extent.
        x0: String,
        /// The extent.
        x1: String,
        /// The extent.
        y0: String,
        /// The extent.
        y1: String,
    },
    /// A GeoTIFF that cannot be read as a terrain (its decoder's error, a missing or bad
    /// GeoTIFF tag, a cell that is not finite, more than one band).
    #[error("{0}")]
    Tiff(String),
    /// A cell without data where a point needs it.
    #[error("row {row}, column {column} is NODATA, and ({x}, {y}) needs it")]
    NoData {
        /// Row from the north (from 1).
        row: usize,
        /// Column from the west (from 1).
        column: usize,
        /// The point.
        x: String,
        /// The point.
        y: String,
    },
}

/// The header keys, lower case, and whether they are a position of the corner or centre.
const POSITION_KEYS: [&str; 4] = ["xllcorner", "xllcenter", "yllcorner", "yllcenter"];

impl<T: Real> TerrainGrid<T> {
    /// Parses an Esri ASCII grid: the header (`ncols`, `nrows`, `xllcorner` or `xllcenter`,
    /// `yllcorner` or `yllcenter`, `cellsize` or `dx` and `dy`, optionally `NODATA_value`;
    /// keys in any case, in any order, one per line), then ncols × nrows values, the north
    /// row first, separated by any white space. Every number is parsed at `T`'s precision;
    /// each value becomes `scale · v + offset` (e.g. depths positive down: scale −1).
    pub fn from_esri_ascii(text: &str, scale: &T, offset: &T) -> Result<Self, TerrainError> {
        let mut header: Vec<(String, String, usize)> = Vec::new();
        let mut lines = text.lines().enumerate().peekable();
        // The header: lines whose first word is not a number.
        while let Some(&(index, line)) = lines.peek() {
            let mut words = line.split_whitespace();
            let Some(key) = words.next() else {
                lines.next();
                continue;
            };
            if T::parse_decimal(key).is_ok() || key.starts_with(['-', '+', '.']) {
                break;
            }
            let line_no = index + 1;
            let (Some(value), None) = (words.next(), words.next()) else {
                return Err(TerrainError::Header {
                    line: line_no,
                    reason: format!("`{}`: a header line is a key and one value", line.trim()),
                });
            };
            let key = key.to_ascii_lowercase();
            if header.iter().any(|(k, _, _)| *k == key) {
                return Err(TerrainError::Header {
                    line: line_no,
                    reason: format!("`{key}` is given twice"),
                });
            }
            header.push((key, value.to_owned(), line_no));
            lines.next();
        }
        let find = |key: &str| header.iter().find(|(k, _, _)| k == key);
        for (key, _, line) in &header {
            let known = ["ncols", "nrows", "cellsize", "dx", "dy", "nodata_value"];
            if !(known.contains(&key.as_str()) || POSITION_KEYS.contains(&key.as_str())) {
                return Err(TerrainError::Header {
                    line: *line,
                    reason: format!("unknown header key `{key}` (expected ncols, nrows, xllcorner or xllcenter, yllcorner or yllcenter, cellsize or dx and dy, NODATA_value)"),
                });
            }
        }
        let last_line = header.last().map_or(1, |h| h.2);
        let missing = |what: &str| TerrainError::Header {
            line: last_line,
            reason: format!("the header has no {what}"),
        };
        let count = |key: &str| -> Result<usize, TerrainError> {
            let (k, v, line) = find(key).ok_or_else(|| missing(key))?;
            match v.parse::<usize>() {
                Ok(n) if n >= 1 => Ok(n),
                _ => Err(TerrainError::HeaderValue {
                    line: *line,
                    key: k.clone(),
                    value: v.clone(),
                    reason: "must be a whole number ≥ 1",
                }),
            }
        };
        let number = |(k, v, line): &(String, String, usize), positive: bool| {
            let bad = |reason| TerrainError::HeaderValue {
                line: *line,
                key: k.clone(),
                value: v.clone(),
                reason,
            };
            let x = T::parse_decimal(v).map_err(|_| bad("must be a finite decimal number"))?;
            if positive && !x.gt_zero() {
                return Err(bad("must be positive"));
            }
            Ok(x)
        };
        let (ncols, nrows) = (count("ncols")?, count("nrows")?);
        let spacing = match (find("cellsize"), find("dx"), find("dy")) {
            (Some(c), None, None) => {
                let c = number(c, true)?;
                [c.clone(), c]
            }
            (None, Some(dx), Some(dy)) => [number(dx, true)?, number(dy, true)?],
            _ => return Err(missing("cellsize (or dx and dy, without cellsize)")),
        };
        let mut origin = [T::zero(), T::zero()];
        for (axis, name) in ["x", "y"].into_iter().enumerate() {
            let corner = find(&format!("{name}llcorner"));
            let centre = find(&format!("{name}llcenter"));
            origin[axis] = match (corner, centre) {
                (Some(c), None) => {
                    let mut half = spacing[axis].clone();
                    half.halve();
                    number(c, false)? + half
                }
                (None, Some(c)) => number(c, false)?,
                _ => {
                    return Err(missing(&format!(
                        "{name}llcorner or {name}llcenter (one of them)"
                    )))
                }
            };
        }
        let nodata = find("nodata_value").map(|h| number(h, false)).transpose()?;
        let expected = ncols.checked_mul(nrows).ok_or(TerrainError::HeaderValue {
            line: last_line,
            key: "ncols × nrows".to_owned(),
            value: format!("{ncols} × {nrows}"),
            reason: "too many cells",
        })?;
        // The values in the file's order (north row first), as many as the file has: the
        // memory follows the file, not the header's claim.
        let mut in_file: Vec<Option<T>> = Vec::new();
        let mut found = 0usize;
        for (index, line) in lines {
            for word in line.split_whitespace() {
                let (row, column) = (found / ncols, found % ncols);
                found += 1;
                if found > expected {
                    continue;
                }
                let v = T::parse_decimal(word).map_err(|_| TerrainError::Value {
                    line: index + 1,
                    row: row + 1,
                    column: column + 1,
                    value: word.to_owned(),
                })?;
                let missing = nodata.as_ref() == Some(&v);
                in_file.push((!missing).then(|| scale.clone() * v + offset));
            }
        }
        if found != expected {
            return Err(TerrainError::Size {
                found,
                ncols,
                nrows,
                expected,
            });
        }
        // `values` runs from the south.
        let values = in_file
            .chunks(ncols)
            .rev()
            .flat_map(|row| row.iter().cloned())
            .collect();
        Ok(Self {
            ncols,
            nrows,
            origin,
            spacing,
            values,
        })
    }

    /// Columns and rows.
    pub fn size(&self) -> (usize, usize) {
        (self.ncols, self.nrows)
    }

    /// The grid's extent: the outer edges of its cells, ([x₀, y₀], [x₁, y₁]).
    pub fn extent(&self) -> ([T; 2], [T; 2]) {
        let counts = [self.ncols, self.nrows];
        let edge = |axis: usize, far: bool| {
            let mut half = self.spacing[axis].clone();
            half.halve();
            if far {
                self.origin[axis].clone()
                    + T::from_int(counts[axis] as i64 - 1) * &self.spacing[axis]
                    + half
            } else {
                self.origin[axis].clone() - half
            }
        };
        (
            [edge(0, false), edge(1, false)],
            [edge(0, true), edge(1, true)],
        )
    }

    /// Z at `p`: bilinear between the four nearest cell centres, continued constant from
    /// the edge within half a cell of it; an error outside the extent or where a cell it
    /// reads is NODATA.
    pub fn elevation(&self, p: &Vector2<T>) -> Result<T, TerrainError> {
        let (low, high) = self.extent();
        let point = [&p.x, &p.y];
        if (0..2).any(|a| *point[a] < low[a] || *point[a] > high[a]) {
            return Err(TerrainError::Outside {
                x: p.x.to_string(),
                y: p.y.to_string(),
                x0: low[0].to_string(),
                x1: high[0].to_string(),
                y0: low[1].to_string(),
                y1: high[1].to_string(),
            });
        }
        // Per axis: the lower index k and the fraction f ∈ [0, 1] of the way to k + 1.
        let counts = [self.ncols, self.nrows];
        let stencil = |axis: usize| -> (usize, T) {
            let s = (point[axis].clone() - &self.origin[axis]) / &self.spacing[axis];
            let last = counts[axis] - 1;
            if last == 0 || !s.gt_zero() {
                return (0, T::zero());
            }
            // The index from the f64 value (an index only); the fraction in T.
            let k = (s.as_f64().floor().max(0.0) as usize).min(last - 1);
            let f = (s - T::from_int(k as i64)).max(T::zero()).min(T::one());
            (k, f)
        };
        let ((mut i, fx), (mut j, fy)) = (stencil(0), stencil(1));
        // Only the cells with a nonzero weight are read (a NODATA cell beside a point on a
        // row or column of centres is not needed).
        let mut i1 = (i + 1).min(self.ncols - 1);
        let mut j1 = (j + 1).min(self.nrows - 1);
        if fx.is_zero() {
            i1 = i;
        } else if fx == T::one() {
            i = i1;
        }
        if fy.is_zero() {
            j1 = j;
        } else if fy == T::one() {
            j = j1;
        }
        let value = |column: usize, row: usize| {
            self.values[row * self.ncols + column]
                .clone()
                .ok_or_else(|| TerrainError::NoData {
                    row: self.nrows - row,
                    column: column + 1,
                    x: p.x.to_string(),
                    y: p.y.to_string(),
                })
        };
        let (v00, v10, v01, v11) = (value(i, j)?, value(i1, j)?, value(i, j1)?, value(i1, j1)?);
        let (gx, gy) = (T::one() - &fx, T::one() - &fy);
        let south = gx.clone() * v00 + fx.clone() * v10;
        let north = gx * v01 + fx * v11;
        Ok(gy * south + fy * north)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    #[cfg(feature = "mpfr")]
    use wbsph_real::Quad;

    const GRID: &str = "ncols 3\nnrows 2\nxllcorner 0\nyllcorner 10\ncellsize 2\nNODATA_value -9999\n1 2 3\n4 5 -9999\n";

    fn grid<T: Real>(text: &str) -> Result<TerrainGrid<T>, TerrainError> {
        TerrainGrid::from_esri_ascii(text, &T::one(), &T::zero())
    }

    fn at<T: Real>(g: &TerrainGrid<T>, x: T, y: T) -> Result<T, TerrainError> {
        g.elevation(&Vector2::new(x, y))
    }

    /// Centres at x = 1, 3, 5 and y = 11 (south row: 4 5 NODATA), 13 (north row: 1 2 3).
    /// At a centre the value itself; between centres the bilinear mean; within half a cell
    /// of the edge the edge's value; outside the extent and next to NODATA, named errors.
    fn values_and_errors<T: Real>() {
        let g = grid::<T>(GRID).unwrap();
        let v = |x: i64, y: i64| at(&g, T::from_int(x), T::from_int(y));
        assert_eq!(g.size(), (3, 2));
        assert_eq!(
            g.extent(),
            (
                [T::zero(), T::from_int(10)],
                [T::from_int(6), T::from_int(14)]
            )
        );
        assert_eq!(v(1, 13).unwrap(), T::one());
        assert_eq!(v(3, 11).unwrap(), T::from_int(5));
        assert_eq!(v(1, 11).unwrap(), T::from_int(4));
        // (2, 12): the mean of 1, 2, 4, 5.
        assert_eq!(v(2, 12).unwrap(), T::from_int(3));
        // Half a cell west of the first column: the column's values.
        assert_eq!(v(0, 13).unwrap(), T::one());
        assert_eq!(v(0, 14).unwrap(), T::one());
        let quarter = at(&g, T::from_ratio(3, 2), T::from_int(13)).unwrap();
        assert_eq!(quarter, T::from_ratio(5, 4));
        let err = v(7, 12).unwrap_err();
        assert!(matches!(err, TerrainError::Outside { .. }), "{err}");
        let err = v(5, 12).unwrap_err();
        assert!(
            matches!(
                err,
                TerrainError::NoData {
                    row: 2,
                    column: 3,
                    ..
                }
            ),
            "{err}"
        );
        // On the north row of centres and above it, the NODATA cell has no weight.
        assert_eq!(v(5, 14).unwrap(), T::from_int(3));
        assert_eq!(v(5, 13).unwrap(), T::from_int(3));
    }

    #[test]
    fn values_and_errors_f64() {
        values_and_errors::<f64>();
    }

    #[cfg(feature = "mpfr")]
    #[test]
    fn values_and_errors_quad() {
        values_and_errors::<Quad>();
    }

    #[cfg(feature = "mpfr")]
    /// Decimals are parsed at the run's precision: 0.1 at 113 bits is not f64's 0.1.
    #[test]
    fn decimals_at_the_run_precision() {
        let text = "ncols 1\nnrows 1\nxllcenter 0\nyllcenter 0\ncellsize 1\n0.1\n";
        let q = grid::<Quad>(text).unwrap();
        let z = at(&q, Quad::from_int(0), Quad::from_int(0)).unwrap();
        assert_eq!(z, Quad::parse_decimal("0.1").unwrap());
        assert!(z != Quad::from_f64_rounded(0.1));
        // Scale and offset: depths positive down, z = −d + 2.
        let d = TerrainGrid::<f64>::from_esri_ascii(text, &-1.0, &2.0).unwrap();
        assert_eq!(d.elevation(&Vector2::new(0.0, 0.0)).unwrap(), 1.9);
    }

    /// Every malformed grid gets an error naming the line and the key or cell.
    #[test]
    fn bad_grids_are_named() {
        let cases = [
            ("ncols 3\nnrows 2\nxllcorner 0\nyllcorner 0\n1 2 3\n4 5 6\n", "no cellsize"),
            ("ncols 3\nnrows 2\nxllcorner 0\nyllcorner 0\ncellsize -1\n1 2 3\n4 5 6\n", "line 5: cellsize = `-1`: must be positive"),
            ("ncols x\nnrows 2\nxllcorner 0\nyllcorner 0\ncellsize 1\n1 2 3\n4 5 6\n", "line 1: ncols = `x`"),
            ("ncols 3\nnrows 2\nxllcorner 0\nyllcorner 0\ncellsize 1\n1 2 3\n4 five 6\n", "line 7, row 2, column 2: `five`"),
            ("ncols 3\nnrows 2\nxllcorner 0\nyllcorner 0\ncellsize 1\n1 2 3\n4 5\n", "5 values for ncols × nrows = 3 × 2 = 6"),
            ("ncols 3\nnrows 2\nxllcorner 0\nyllcorner 0\ncellsize 1\n1 2 3\n4 5 6 7\n", "7 values"),
            ("ncols 3\nnrows 2\nxllcorner 0\nxllcenter 0\nyllcorner 0\ncellsize 1\n1 2 3\n4 5 6\n", "xllcorner or xllcenter"),
            ("ncols 3\nnrows 2\nzllcorner 0\nyllcorner 0\ncellsize 1\n1 2 3\n4 5 6\n", "unknown header key `zllcorner`"),
            ("ncols 3\nncols 2\n", "line 2: `ncols` is given twice"),
            ("ncols 3\nnrows 2\nxllcorner 0\nyllcorner 0\ncellsize 1\n1 2 inf\n4 5 6\n", "`inf` is not a finite number"),
        ];
        for (text, needle) in cases {
            let err = grid::<f64>(text).unwrap_err().to_string();
            assert!(err.contains(needle), "{needle:?} not in {err:?}");
        }
    }

    /// Marsaglia's xorshift64 from `seed`: the fuzzes' fixed stream of numbers.
    pub(super) fn xorshift(mut state: u64) -> impl FnMut() -> u64 {
        move || {
            state ^= state << 13;
            state ^= state >> 7;
            state ^= state << 17;
            state
        }
    }

    /// A fuzz of mutated grid files (3000 cases from a fixed seed: characters deleted,
    /// duplicated or replaced, lines swapped): parsing and interpolating never panic.
    #[test]
    fn mutated_grids_never_panic() {
        let mut next = xorshift(0x9e37_79b9_7f4a_7c15);
        let alphabet = b" \n-+.0123456789eEnxyNODATA_value";
        let mut parsed = 0;
        for _ in 0..3000 {
            let mut bytes = GRID.as_bytes().to_vec();
            for _ in 0..1 + next() % 4 {
                let at = (next() as usize) % bytes.len().max(1);
                let c = alphabet[(next() as usize) % alphabet.len()];
                match next() % 3 {
                    0 if !bytes.is_empty() => {
                        bytes.remove(at);
                    }
                    1 => bytes.insert(at, c),
                    _ if !bytes.is_empty() => bytes[at] = c,
                    _ => {}
                }
            }
            let text = String::from_utf8_lossy(&bytes);
            if let Ok(g) = grid::<f64>(&text) {
                parsed += 1;
                let (low, high) = g.extent();
                for (x, y) in [
                    (low[0], low[1]),
                    (high[0], high[1]),
                    (3.0, 12.0),
                    (-1e300, 0.0),
                ] {
                    let _ = at(&g, x, y);
                }
            }
        }
        // Some mutations leave a valid grid (e.g. a changed value): both paths ran.
        assert!(parsed > 100 && parsed < 3000, "{parsed} parsed");
    }
}
