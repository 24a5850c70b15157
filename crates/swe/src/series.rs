//! A quantity given as a function of time by a table: the forcing of a side (the water level
//! of a wave maker, the discharge of a hydrograph).

use core::fmt;
use wbsph_real::Real;

/// Why a table is not a time series: the row (0-based) and the reason, with the value.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
#[error("time series row {row}: {reason}")]
pub struct SeriesError {
    /// The row, counted from 0.
    pub row: usize,
    /// What is wrong, with the value.
    pub reason: String,
}

/// A piecewise-linear function of time through the rows (t_k, v_k), t_0 < t_1 < … :
///
/// v(t) = v_k + (t − t_k)/(t_{k+1} − t_k) · (v_{k+1} − v_k) on [t_k, t_{k+1}],
///
/// held at v_0 before t_0 and at the last value after the last time (a wave maker at rest
/// before it starts and after it stops). One row is a constant. Every number is at the
/// precision of `T`, so a table read from decimals at 113 bits forces a 113-bit run with
/// 113-bit values.
#[derive(Debug, Clone, PartialEq)]
pub struct TimeSeries<T> {
    times: Vec<T>,
    values: Vec<T>,
}

impl<T: Real> TimeSeries<T> {
    /// The series through `rows` (t, v): at least one row, every number finite, the times
    /// strictly increasing.
    pub fn new(rows: Vec<(T, T)>) -> Result<Self, SeriesError> {
        if rows.is_empty() {
            return Err(SeriesError {
                row: 0,
                reason: "no rows: a time series needs at least one (t, value)".to_owned(),
            });
        }
        for (row, (t, v)) in rows.iter().enumerate() {
            for (name, x) in [("t", t), ("value", v)] {
                if !x.is_finite() {
                    return Err(SeriesError {
                        row,
                        reason: format!("{name} = {x}: must be finite"),
                    });
                }
            }
            if row > 0 && !(rows[row - 1].0 < *t) {
                return Err(SeriesError {
                    row,
                    reason: format!(
                        "t = {t} does not follow t = {} of the row before: times must increase",
                        rows[row - 1].0
                    ),
                });
            }
        }
        let (times, values) = rows.into_iter().unzip();
        Ok(Self { times, values })
    }

    /// A constant v(t) = `value` (one row at t = 0).
    pub fn constant(value: T) -> Result<Self, SeriesError> {
        Self::new(vec![(T::zero(), value)])
    }

    /// The rows' times t_k.
    pub fn times(&self) -> &[T] {
        &self.times
    }

    /// The rows' values v_k.
    pub fn values(&self) -> &[T] {
        &self.values
    }

    /// v(t), linear between rows, held beyond the first and last (see [`TimeSeries`]). At a
    /// row's time it is that row's value exactly.
    pub fn at(&self, t: &T) -> T {
        let n = self.times.len();
        // The first row whose time exceeds t: t lies in [t_{k−1}, t_k).
        let k = self.times.partition_point(|tk| tk <= t);
        if k == 0 {
            return self.values[0].clone();
        }
        if k == n {
            return self.values[n - 1].clone();
        }
        let (t0, t1) = (&self.times[k - 1], &self.times[k]);
        let (v0, v1) = (&self.values[k - 1], &self.values[k]);
        if t == t0 {
            return v0.clone();
        }
        let fraction = (t.clone() - t0) / (t1.clone() - t0);
        v0.clone() + fraction * (v1.clone() - v0)
    }
}

impl<T: fmt::Display> fmt::Display for TimeSeries<T> {
    /// `v` for a constant, else `series of N rows, t ∈ [t_0, t_N]`.
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match (self.times.first(), self.times.last()) {
            (Some(_), Some(_)) if self.times.len() == 1 => write!(f, "{}", self.values[0]),
            (Some(first), Some(last)) => write!(
                f,
                "series of {} rows, t in [{first}, {last}]",
                self.times.len()
            ),
            _ => f.write_str("empty series"),
        }
    }
}
