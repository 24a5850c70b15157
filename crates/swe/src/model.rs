//! The shallow-water model on the line or in the plane: an operator on its cloud, the bottom
//! at every cloud index, and the rules that set the ghosts' states.

use crate::ghosts::{fill_ghosts, GhostRule, Imposed};
use crate::{Boundary, ModelError, Side};
use wbsph_real::Real;
use wbsph_sph::plane::{AxisBoundary, Plane};
use wbsph_sph::{Components, Geometry, ParticleSet, SpatialOperator};

/// The cloud of an operator.
type CloudOf<T, O> = <<O as SpatialOperator<T>>::Geometry as Geometry>::Cloud<T>;
/// A position in the geometry of an operator.
pub type PointOf<T, O> = <CloudOf<T, O> as ParticleSet<T>>::Point;

/// The shallow-water model: a space discretization on real particles plus ghosts, the
/// bottom Z at every cloud index, and the boundary conditions that set the ghost states, for
/// any [`SpatialOperator`] on the line ([`ModelSpec`](crate::ModelSpec)) or in the plane
/// ([`PlanarSpec`](crate::PlanarSpec)).
#[derive(Debug, Clone)]
pub struct ShallowWater<T: Real, O: SpatialOperator<T>> {
    operator: O,
    bottom: Vec<T>,
    ghosts: Vec<GhostRule<T>>,
    smoothing_length: T,
}

impl<T: Real, O: SpatialOperator<T>> ShallowWater<T, O> {
    /// The model of `operator` with the bottom at every cloud index, its ghost rules and ℓ.
    pub(crate) fn from_parts(
        operator: O,
        bottom: Vec<T>,
        ghosts: Vec<GhostRule<T>>,
        smoothing_length: T,
    ) -> Self {
        Self {
            operator,
            bottom,
            ghosts,
            smoothing_length,
        }
    }

    /// The operator (its cloud includes the ghosts).
    pub fn operator(&self) -> &O {
        &self.operator
    }

    /// The positions of the real particles.
    pub fn positions(&self) -> &[PointOf<T, O>] {
        let cloud = self.operator.cloud();
        &cloud.positions()[cloud.real()]
    }

    /// The volumes ω_i of the real particles.
    pub fn volumes(&self) -> &[T] {
        let cloud = self.operator.cloud();
        &cloud.volumes()[cloud.real()]
    }

    /// The position of real particle `i` as text, for messages: `x` or `(x, y)`.
    pub fn position_text(&self, i: usize) -> String {
        let cloud = self.operator.cloud();
        cloud.position_text(cloud.real().start + i)
    }

    /// Bottom Z at every cloud index (ghosts included).
    pub fn cloud_bottom(&self) -> &[T] {
        &self.bottom
    }

    /// Bottom Z_i at the real particles.
    pub fn bottom(&self) -> &[T] {
        &self.bottom[self.operator.cloud().real()]
    }

    /// Smoothing length ℓ.
    pub fn smoothing_length(&self) -> &T {
        &self.smoothing_length
    }

    /// Gravity g.
    pub fn gravity(&self) -> &T {
        self.operator.gravity()
    }

    /// Depths h_i = max(0, level − Z_i) of a lake at rest at free-surface `level`: dry where
    /// the bottom rises above the level (valid only for an operator that takes dry states,
    /// [`SpatialOperator::dry_states`]; the others get [`ModelError::DryParticle`]).
    pub fn lake_at_rest_depth(&self, level: &T) -> Result<Vec<T>, ModelError> {
        let depth: Vec<T> = (self.bottom().iter())
            .map(|z| (level.clone() - z).max(T::zero()))
            .collect();
        let rest = vec![T::zero(); depth.len()];
        self.validate_state(
            &depth,
            <O::Geometry as Geometry>::Vector::from_fn(|_| &rest[..]),
        )?;
        Ok(depth)
    }

    /// Checks a state of the real particles: h finite and ≥ 0, q finite and, unless the
    /// operator takes dry states ([`SpatialOperator::dry_states`]), h > 0 and H = h + Z > 0
    /// (the paper's scheme divides by H): a dry particle is then a
    /// [`ModelError::DryParticle`] that names the schemes which take it.
    pub fn validate_state(
        &self,
        h: &[T],
        q: <O::Geometry as Geometry>::Vector<&[T]>,
    ) -> Result<(), ModelError> {
        let scheme = StateRules {
            dry_states: self.operator.dry_states(),
            dry_capable: self.operator.dry_capable(),
            name: self.operator.name(),
        };
        check_state(h, q.as_slice(), self.bottom(), scheme, &|i| {
            self.position_text(i)
        })
    }

    /// Sets the ghost entries of cloud-indexed `h` and `q` (one vector per axis) from the
    /// real entries and the boundary conditions at time `time` (which only a forced side,
    /// [`Boundary::Hydrograph`] or [`Boundary::Level`], reads).
    pub fn fill_ghosts(&self, time: &T, h: &mut [T], q: &mut [Vec<T>]) {
        let context = (self.operator.gravity(), time, &self.bottom[..]);
        fill_ghosts(&self.ghosts, context, h, q);
    }

    /// Some side is forced by a time series ([`Boundary::is_forced`]): its ghosts depend on
    /// the time of each stage.
    pub fn is_forced(&self) -> bool {
        (self.ghosts.iter())
            .any(|rule| (rule.imposed.as_ref()).is_some_and(|imposed| imposed.boundary.is_forced()))
    }
}

impl<T: Real, O: SpatialOperator<T, Geometry = Plane>> ShallowWater<T, O> {
    /// The planar model of `operator` over the bottom Z of its real particles: its ghosts
    /// (mirror images across walls and open sides) copy their sources, the discharge
    /// components across walls negated. Open sides are transmissive until
    /// [`with_side_conditions`](Self::with_side_conditions) imposes inflow or outflow.
    pub fn planar(operator: O, bottom: Vec<T>, smoothing_length: T) -> Result<Self, ModelError> {
        let cloud = operator.cloud();
        let n = cloud.real_len();
        if bottom.len() != n {
            return Err(ModelError::Length {
                field: "bottom",
                got: bottom.len(),
                expected: n,
            });
        }
        for (i, z) in bottom.iter().enumerate() {
            if !z.is_finite() {
                return Err(ModelError::InvalidValue {
                    field: "bottom",
                    index: i,
                    x: cloud.position_text(i),
                    value: z.to_string(),
                    requirement: "must be finite",
                });
            }
        }
        let mut full = bottom.clone();
        full.extend(cloud.images().iter().map(|g| bottom[g.source].clone()));
        let ghosts = (cloud.images().iter().enumerate())
            .map(|(k, image)| GhostRule {
                ghost: n + k,
                source: image.source,
                reflect: image.reflect,
                imposed: None,
            })
            .collect();
        Ok(Self::from_parts(operator, full, ghosts, smoothing_length))
    }

    /// Imposes `lower` and `upper` on the two sides of the open axis `axis` (0 for x, 1 for
    /// y) through their ghosts, as on the line ([`Boundary::Inflow`], [`Boundary::Outflow`],
    /// their forced forms [`Boundary::Hydrograph`] and [`Boundary::Level`], or
    /// [`Boundary::Transmissive`], the open sides' default). The discharge of an inflow is
    /// the component of q along the axis (positive towards +x or +y); the tangential
    /// component is 0 at an inflow and copied from the anchor at an outflow. Each ghost takes
    /// the state imposed from its anchor, the real particle nearest to the ghost's foot on
    /// the side: on a lattice, the row's first particle, so a channel whose state does not
    /// vary across it sees exactly the line's condition.
    pub fn with_side_conditions(
        mut self,
        axis: usize,
        lower: Boundary<T>,
        upper: Boundary<T>,
    ) -> Result<Self, ModelError> {
        const AXIS_NAMES: [&str; 2] = ["x", "y"];
        let axis_name = AXIS_NAMES[axis.min(1)];
        let cloud = self.operator.cloud();
        let domain = cloud.domain();
        for (condition, side) in [(&lower, "lower"), (&upper, "upper")] {
            let error = |reason: String| ModelError::PlanarSide {
                axis: axis_name,
                side,
                reason,
            };
            if axis > 1 {
                return Err(error(format!("axis {axis}: must be 0 (x) or 1 (y)")));
            }
            if domain.boundaries[axis] != AxisBoundary::Open {
                return Err(error(format!(
                    "an {} condition needs an open side, not {}",
                    condition.name(),
                    domain.boundaries[axis].name()
                )));
            }
            match condition {
                Boundary::Inflow { discharge } if !discharge.is_finite() => {
                    return Err(error(format!(
                        "inflow discharge {discharge} must be finite"
                    )));
                }
                Boundary::Outflow { depth } if !(depth.is_finite() && depth.gt_zero()) => {
                    return Err(error(format!(
                        "outflow depth {depth} must be positive and finite"
                    )));
                }
                Boundary::Inflow { .. }
                | Boundary::Outflow { .. }
                | Boundary::Hydrograph { .. }
                | Boundary::Level { .. }
                | Boundary::Transmissive => {}
                Boundary::Wall | Boundary::Periodic => {
                    return Err(error(format!(
                        "{} is set by the cloud's rectangle (AxisBoundary), not as a side condition",
                        condition.name()
                    )));
                }
            }
        }
        let n = cloud.real_len();
        let other = 1 - axis;
        let mut imposed: Vec<(usize, Imposed<T>)> = Vec::new();
        for (side, condition) in [(Side::Left, &lower), (Side::Right, &upper)] {
            let wall = match side {
                Side::Left => &domain.lower[axis],
                Side::Right => &domain.upper[axis],
            };
            let beyond = |v: &T| match side {
                Side::Left => v < wall,
                Side::Right => v > wall,
            };
            let ghosts: Vec<(usize, usize)> = (cloud.images().iter().enumerate())
                .filter(|(k, image)| image.flip[axis] && beyond(&cloud.positions()[n + k][axis]))
                .map(|(k, image)| (n + k, image.source))
                .collect();
            // The anchors are among the sources of this side's ghosts (the particles within
            // a support of it); f64 distances suffice to pick the nearest.
            let sources: Vec<usize> = ghosts.iter().map(|&(_, s)| s).collect();
            let wall_f64 = wall.as_f64();
            for &(ghost, source) in &ghosts {
                let foot = cloud.positions()[source][other].as_f64();
                let anchor = sources
                    .iter()
                    .copied()
                    .min_by(|&a, &b| {
                        let distance = |k: usize| {
                            let p = &cloud.positions()[k];
                            (p[axis].as_f64() - wall_f64).hypot(p[other].as_f64() - foot)
                        };
                        distance(a).total_cmp(&distance(b)).then(a.cmp(&b))
                    })
                    .expect("a ghost has a source");
                let image = &cloud.images()[ghost - n];
                let rule = Imposed {
                    boundary: condition.clone(),
                    side,
                    axis,
                    anchor,
                    reflect_tangential: image.reflect[other],
                };
                imposed.push((ghost, rule));
            }
        }
        for rule in &mut self.ghosts {
            if rule.imposed.as_ref().is_some_and(|i| i.axis == axis) {
                rule.imposed = None;
            }
        }
        for (ghost, rule) in imposed {
            if matches!(rule.boundary, Boundary::Transmissive) {
                continue;
            }
            let target = (self.ghosts.iter_mut())
                .find(|r| r.ghost == ghost)
                .expect("every ghost has a rule");
            target.imposed = Some(rule);
        }
        Ok(self)
    }
}

impl<T: Real, S: wbsph_sph::PairScheme<T, Plane>>
    ShallowWater<T, wbsph_sph::PairOperator<T, Plane, S>>
{
    /// The ghosts' dependencies: (ghost, source, anchor of an imposed side) per ghost, in
    /// whole-cloud indices.
    pub(crate) fn ghost_dependencies(
        &self,
    ) -> impl Iterator<Item = (usize, usize, Option<usize>)> + '_ {
        (self.ghosts.iter()).map(|rule| {
            (
                rule.ghost,
                rule.source,
                rule.imposed.as_ref().map(|i| i.anchor),
            )
        })
    }

    /// This model on the real particles `keep` (increasing indices) and the ghosts whose
    /// source and anchor are kept ([`PairOperator::part`](wbsph_sph::PairOperator::part)):
    /// the bottom and the ghosts' rules renumbered. Returns the part's indices.
    /// `owned` marks the part's own real particles (see the operator's `part`).
    pub fn part(
        &self,
        keep: &[usize],
        owned: &[bool],
    ) -> Result<(Self, wbsph_sph::plane::PartIndices), ModelError> {
        let whole = self.operator.cloud();
        let mut kept = vec![false; whole.len()];
        for &i in keep {
            kept[i] = true;
        }
        let rule_of: std::collections::HashMap<usize, &GhostRule<T>> =
            self.ghosts.iter().map(|r| (r.ghost, r)).collect();
        let ghost_kept = |g: usize| {
            rule_of.get(&g).is_some_and(|rule| {
                kept[rule.source] && rule.imposed.as_ref().is_none_or(|i| kept[i.anchor])
            })
        };
        let (operator, indices) = self.operator.part(keep, owned, ghost_kept)?;
        let local = indices.inverse(whole.len());
        let bottom = indices
            .cloud
            .iter()
            .map(|&g| self.bottom[g].clone())
            .collect();
        let ghosts = (self.ghosts.iter())
            .filter_map(|rule| {
                let ghost = local[rule.ghost]?;
                let imposed = match &rule.imposed {
                    Some(imposed) => Some(Imposed {
                        anchor: local[imposed.anchor].expect("a kept ghost's anchor is kept"),
                        ..imposed.clone()
                    }),
                    None => None,
                };
                Some(GhostRule {
                    ghost,
                    source: local[rule.source].expect("a kept ghost's source is kept"),
                    reflect: rule.reflect,
                    imposed,
                })
            })
            .collect();
        let model = Self::from_parts(operator, bottom, ghosts, self.smoothing_length.clone());
        Ok((model, indices))
    }
}

/// What an operator requires of a state (see [`ShallowWater::validate_state`]).
#[derive(Clone, Copy)]
struct StateRules {
    dry_states: bool,
    dry_capable: bool,
    name: &'static str,
}

/// [`ShallowWater::validate_state`] for one float type, whatever the operator: `q` has one
/// slice per axis, `position(i)` names real particle i.
fn check_state<T: Real>(
    h: &[T],
    q: &[&[T]],
    z: &[T],
    rules: StateRules,
    position: &dyn Fn(usize) -> String,
) -> Result<(), ModelError> {
    let n = z.len();
    const FIELDS: [&str; 2] = ["qx", "qy"];
    let q_name = |axis: usize| if q.len() == 1 { "q" } else { FIELDS[axis] };
    let lengths = core::iter::once(("h", h.len()))
        .chain(q.iter().enumerate().map(|(a, q)| (q_name(a), q.len())));
    for (field, len) in lengths {
        if len != n {
            return Err(ModelError::Length {
                field,
                got: len,
                expected: n,
            });
        }
    }
    let invalid = |field, index: usize, value: &T, requirement| ModelError::InvalidValue {
        field,
        index,
        x: position(index),
        value: value.to_string(),
        requirement,
    };
    for i in 0..n {
        if !h[i].is_finite() {
            return Err(invalid("h", i, &h[i], "must be finite"));
        }
        if h[i] < T::zero() {
            return Err(invalid("h", i, &h[i], "depth must not be negative"));
        }
        for (axis, q) in q.iter().enumerate() {
            if !q[i].is_finite() {
                return Err(invalid(q_name(axis), i, &q[i], "must be finite"));
            }
        }
        if rules.dry_states {
            continue;
        }
        let free_surface = h[i].clone() + &z[i];
        if h[i] == T::zero() || free_surface <= T::zero() {
            return Err(ModelError::DryParticle {
                index: i,
                x: position(i),
                depth: h[i].to_string(),
                free_surface: free_surface.to_string(),
                scheme: rules.name,
                reason: if rules.dry_capable {
                    "its flux is not positivity preserving"
                } else {
                    "it divides by H = h + Z or by h, and has no positivity proof"
                },
            });
        }
    }
    Ok(())
}
