use crate::{CubicSpline, Kernel, QuinticSpline, WendlandC2, WendlandC4};
use core::fmt;
use core::str::FromStr;
use thiserror::Error;
use wbsph_real::Real;

/// The built-in kernels, chosen by name at run time (`"cubic"`, `"wendland-c2"`,
/// `"wendland-c4"`, `"quintic"`).
///
/// Kernels are evaluated once per pair when the (fixed) particles are set up, never in the
/// time loop, so dispatching on this enum costs nothing measurable.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum KernelKind {
    /// [`CubicSpline`].
    Cubic,
    /// [`WendlandC2`].
    WendlandC2,
    /// [`WendlandC4`].
    WendlandC4,
    /// [`QuinticSpline`].
    Quintic,
}

impl KernelKind {
    /// Every built-in kernel.
    pub const ALL: [KernelKind; 4] = [
        KernelKind::Cubic,
        KernelKind::WendlandC2,
        KernelKind::WendlandC4,
        KernelKind::Quintic,
    ];
}

/// A kernel name that is not one of [`KernelKind::ALL`].
#[derive(Debug, Clone, PartialEq, Eq, Error)]
#[error("unknown kernel `{name}` (expected one of: cubic, wendland-c2, wendland-c4, quintic)")]
pub struct UnknownKernel {
    /// The name given.
    pub name: String,
}

impl FromStr for KernelKind {
    type Err = UnknownKernel;
    fn from_str(name: &str) -> Result<Self, UnknownKernel> {
        KernelKind::ALL
            .into_iter()
            .find(|kind| kind.name() == name.trim())
            .ok_or_else(|| UnknownKernel {
                name: name.to_owned(),
            })
    }
}

impl fmt::Display for KernelKind {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
}

macro_rules! dispatch {
    ($self:ident, $k:ident => $e:expr) => {
        match $self {
            KernelKind::Cubic => {
                let $k = CubicSpline;
                $e
            }
            KernelKind::WendlandC2 => {
                let $k = WendlandC2;
                $e
            }
            KernelKind::WendlandC4 => {
                let $k = WendlandC4;
                $e
            }
            KernelKind::Quintic => {
                let $k = QuinticSpline;
                $e
            }
        }
    };
}

impl Kernel for KernelKind {
    fn name(&self) -> &'static str {
        dispatch!(self, k => k.name())
    }
    fn support<T: Real>(&self) -> T {
        dispatch!(self, k => k.support())
    }
    fn profile<T: Real>(&self, q: &T) -> T {
        dispatch!(self, k => k.profile(q))
    }
    fn profile_derivative<T: Real>(&self, q: &T) -> T {
        dispatch!(self, k => k.profile_derivative(q))
    }
    fn planar_moment<T: Real>(&self) -> T {
        dispatch!(self, k => k.planar_moment())
    }
}
