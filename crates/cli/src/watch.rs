//! What a run watches besides its state, for the reader of a flood: gauges (the state at
//! named points over time, `gauges.csv`) and, per particle, the largest depth, the largest
//! speed and the arrival time over the run (columns of `solution.csv`, a map). Both read
//! the state at the end of every step (and at t = 0) at the run's precision, and are saved
//! with checkpoints, so a resumed run's records are the uninterrupted run's.

use crate::driver::SavedState;
use crate::error::CliError;
use crate::stepper::{Points, Stepper};
use serde::{Deserialize, Serialize};
use wbsph::real::Real;

/// A gauge as given: its name and its position (decimal text, at the run's precision).
#[derive(Debug, Clone, PartialEq, Eq, Serialize, Deserialize)]
pub struct GaugeSpec {
    /// Name, as in the `gauge` column of `gauges.csv`.
    pub name: String,
    /// x.
    pub x: String,
    /// y.
    pub y: String,
}

impl GaugeSpec {
    /// The gauges `case` is read at by default ([`PlanarCase::gauges`](wbsph::swe::PlanarCase::gauges): Briggs et al.'s on
    /// the conical island).
    pub fn of_case(case: wbsph::swe::PlanarCase) -> Vec<Self> {
        (case.gauges().iter())
            .map(|(name, x, y)| GaugeSpec {
                name: (*name).to_owned(),
                x: (*x).to_owned(),
                y: (*y).to_owned(),
            })
            .collect()
    }

    /// Parses `NAME,X,Y` (the `--gauge` option).
    pub fn parse(text: &str) -> Result<Self, CliError> {
        let parts: Vec<&str> = text.split(',').map(str::trim).collect();
        match parts.as_slice() {
            [name, x, y] if !name.is_empty() => {
                for (axis, v) in [("x", x), ("y", y)] {
                    if !f64::parse_decimal(v).is_ok_and(f64::is_finite) {
                        return Err(CliError::option(
                            "gauge",
                            text,
                            &format!("{axis} = `{v}` is not a finite decimal number"),
                        ));
                    }
                }
                Ok(Self {
                    name: (*name).to_owned(),
                    x: (*x).to_owned(),
                    y: (*y).to_owned(),
                })
            }
            _ => Err(CliError::option(
                "gauge",
                text,
                "expected NAME,X,Y (a name, then the position)",
            )),
        }
    }
}

/// What a run watches: gauges, how often they are read, and per-particle maxima. Part of
/// the run's [`OutputPlan`](crate::driver::OutputPlan) and of a planar checkpoint's record.
#[derive(Debug, Clone, Default, PartialEq, Eq, Serialize, Deserialize)]
pub struct WatchPlan {
    /// Gauges read into `gauges.csv` (planar runs).
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub gauges: Vec<GaugeSpec>,
    /// Steps between gauge readings (`None`: every step); the end is always read.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub gauge_every: Option<u64>,
    /// Per-particle maxima (max depth, max speed, arrival time) as columns of
    /// `solution.csv`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub maxima: Option<MaximaPlan>,
}

/// Per-particle maxima asked for: the depth at which a particle counts as reached.
#[derive(Debug, Clone, PartialEq, Eq, Serialize, Deserialize)]
pub struct MaximaPlan {
    /// A particle's arrival time is the first time its depth is at least this (decimal
    /// text, metres).
    pub arrival_depth: String,
}

/// The depth at which a particle counts as reached, unless given: 1 mm.
pub const DEFAULT_ARRIVAL_DEPTH: &str = "0.001";

/// Where a gauge reads: the real particle nearest to its position (the least index among
/// equally near ones), which it follows for the whole run.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct GaugeAt {
    /// The gauge's name.
    pub name: String,
    /// The position given.
    pub position: [f64; 2],
    /// The particle read.
    pub particle: usize,
    /// Its position.
    pub particle_position: [f64; 2],
}

/// The header of `gauges.csv`: one row per gauge and reading, every digit.
pub const GAUGES_HEADER: [&str; 6] = ["t", "gauge", "h", "u", "v", "H"];

/// The columns per-particle maxima add to `solution.csv`: max h, max |u| and the arrival
/// time (empty where the particle was never reached).
pub const MAXIMA_HEADER: [&str; 3] = ["max_depth", "max_speed", "arrival_time"];

/// The per-particle maxima of a checkpoint, as text.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct SavedMaxima {
    /// max h.
    pub depth: Vec<String>,
    /// max |u|.
    pub speed: Vec<String>,
    /// Arrival times ("" never).
    pub arrival: Vec<String>,
}

struct Maxima<T> {
    arrival_depth: T,
    depth: Vec<T>,
    speed: Vec<T>,
    arrival: Vec<Option<T>>,
}

/// Gauges and maxima during a run.
pub(crate) struct Watch<T> {
    gauges: Vec<GaugeAt>,
    every: u64,
    /// Rows of `gauges.csv` so far (a resumed run continues its checkpoint's).
    rows: Vec<Vec<String>>,
    maxima: Option<Maxima<T>>,
}

fn parse<T: Real>(what: &str, text: &str) -> Result<T, CliError> {
    T::parse_decimal(text).map_err(|e| CliError::Case(format!("{what} `{text}`: {e}")))
}

/// The index of the real particle nearest to `g` (the least among equally near).
fn nearest<T: Real>(points: &[nalgebra::Vector2<T>], g: &nalgebra::Vector2<T>) -> usize {
    let distance =
        |p: &nalgebra::Vector2<T>| (p.x.clone() - &g.x).square() + (p.y.clone() - &g.y).square();
    let mut best = (0, distance(&points[0]));
    for (i, p) in points.iter().enumerate().skip(1) {
        let d = distance(p);
        if d < best.1 {
            best = (i, d);
        }
    }
    best.0
}

impl<T: Real> Watch<T> {
    /// The watch of `plan`'s gauges and maxima, continuing a resumed run's records, or
    /// starting from the state at t = 0.
    pub fn new(
        sim: &dyn Stepper<T>,
        plan: &WatchPlan,
        previous: Option<&SavedState>,
    ) -> Result<Self, CliError> {
        let (gauges, every, maxima) = (
            &plan.gauges,
            plan.gauge_every.unwrap_or(1),
            plan.maxima.as_ref(),
        );
        let state = sim.state();
        let located = match (state.points, gauges.is_empty()) {
            (_, true) => Vec::new(),
            (Points::Plane(points), false) => (gauges.iter())
                .map(|g| {
                    let at = nalgebra::Vector2::new(
                        parse::<T>("gauge x", &g.x)?,
                        parse::<T>("gauge y", &g.y)?,
                    );
                    let particle = nearest(points, &at);
                    let p = &points[particle];
                    Ok(GaugeAt {
                        name: g.name.clone(),
                        position: [at.x.as_f64(), at.y.as_f64()],
                        particle,
                        particle_position: [p.x.as_f64(), p.y.as_f64()],
                    })
                })
                .collect::<Result<Vec<_>, CliError>>()?,
            (Points::Line(_), false) => {
                return Err(CliError::option(
                    "gauge",
                    &gauges[0].name,
                    "gauges apply to planar runs",
                ))
            }
        };
        if every == 0 {
            return Err(CliError::option("gauge-every", "0", "must be at least 1"));
        }
        let n = state.depth.len();
        let maxima = match (maxima, previous.and_then(|p| p.maxima.as_ref())) {
            (None, _) => None,
            (Some(plan), saved) => {
                let arrival_depth: T = parse("arrival depth", &plan.arrival_depth)?;
                if !(arrival_depth.is_finite() && arrival_depth.gt_zero()) {
                    return Err(CliError::option(
                        "arrival-depth",
                        &plan.arrival_depth,
                        "must be positive and finite",
                    ));
                }
                Some(match saved {
                    Some(s) if s.depth.len() == n => Maxima {
                        arrival_depth,
                        depth: (s.depth.iter())
                            .map(|t| parse("checkpoint max_depth", t))
                            .collect::<Result<_, _>>()?,
                        speed: (s.speed.iter())
                            .map(|t| parse("checkpoint max_speed", t))
                            .collect::<Result<_, _>>()?,
                        arrival: (s.arrival.iter())
                            .map(|t| {
                                if t.is_empty() {
                                    Ok(None)
                                } else {
                                    parse("checkpoint arrival_time", t).map(Some)
                                }
                            })
                            .collect::<Result<_, _>>()?,
                    },
                    _ => Maxima {
                        arrival_depth,
                        depth: vec![T::zero(); n],
                        speed: vec![T::zero(); n],
                        arrival: vec![None; n],
                    },
                })
            }
        };
        let mut watch = Self {
            gauges: located,
            every,
            rows: previous.map(|p| p.gauges.clone()).unwrap_or_default(),
            maxima,
        };
        if previous.is_none() {
            watch.observe(sim, true);
        }
        Ok(watch)
    }

    /// Whether there is anything to watch.
    pub fn is_idle(&self) -> bool {
        self.gauges.is_empty() && self.maxima.is_none()
    }

    /// Reads the state after a step (or at t = 0): the maxima always, the gauges every
    /// `every` steps or when `gauges_due`.
    pub fn observe(&mut self, sim: &dyn Stepper<T>, gauges_due: bool) {
        let read_gauges = !self.gauges.is_empty() && (gauges_due || sim.steps() % self.every == 0);
        if !read_gauges && self.maxima.is_none() {
            return;
        }
        let state = sim.state();
        let velocity = sim.velocity();
        let speed = |i: usize| {
            (velocity.iter())
                .fold(T::zero(), |s, u| s + u[i].square())
                .sqrt()
        };
        if let Some(m) = &mut self.maxima {
            let t = sim.time();
            for (i, h) in state.depth.iter().enumerate() {
                if *h > m.depth[i] {
                    m.depth[i] = h.clone();
                }
                let s = speed(i);
                if s > m.speed[i] {
                    m.speed[i] = s;
                }
                if m.arrival[i].is_none() && *h >= m.arrival_depth {
                    m.arrival[i] = Some(t.clone());
                }
            }
        }
        if read_gauges {
            let time = sim.time().to_string();
            for g in &self.gauges {
                let i = g.particle;
                let h = &state.depth[i];
                self.rows.push(vec![
                    time.clone(),
                    g.name.clone(),
                    h.to_string(),
                    velocity[0][i].to_string(),
                    velocity[1][i].to_string(),
                    (h.clone() + &state.bottom[i]).to_string(),
                ]);
            }
        }
    }

    /// Reads the gauges at the end, unless this step's reading is already there.
    pub fn finish(&mut self, sim: &dyn Stepper<T>) {
        let time = sim.time().to_string();
        let last = self.rows.last().map(|r| r[0].clone());
        if !self.gauges.is_empty() && last.as_deref() != Some(time.as_str()) {
            // The maxima have read this state already; reading it again changes none.
            self.observe(sim, true);
        }
    }

    /// Where the gauges read.
    pub fn gauges(&self) -> &[GaugeAt] {
        &self.gauges
    }

    /// The gauge rows so far.
    pub fn rows(&self) -> &[Vec<String>] {
        &self.rows
    }

    /// The maxima as text, for a checkpoint.
    pub fn saved_maxima(&self) -> Option<SavedMaxima> {
        let m = self.maxima.as_ref()?;
        let text = |v: &[T]| v.iter().map(|x| x.to_string()).collect();
        Some(SavedMaxima {
            depth: text(&m.depth),
            speed: text(&m.speed),
            arrival: (m.arrival.iter())
                .map(|a| a.as_ref().map_or(String::new(), |t| t.to_string()))
                .collect(),
        })
    }
}
