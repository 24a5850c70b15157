use wbsph_real::Real;

/// Built-in bottom profiles Z(x), evaluated at the type's precision (decimal parameters are
/// built from ratios, never through `f64`).
#[derive(Debug, Clone, PartialEq)]
pub enum Topography<T> {
    /// Z = c.
    Flat(T),
    /// Z = a e^{sin x − 1}: the paper's lake-at-rest bottom (Section 4, Figure 1) with a = 0.4.
    SineExponential {
        /// Amplitude a.
        amplitude: T,
    },
    /// Z = max(0, b − c (x − x₀)²): the Goutal–Maurel bump (b = 0.2, c = 0.05, x₀ = 10), the
    /// bottom of the paper's G1–G3 cases.
    Bump {
        /// Crest height b.
        height: T,
        /// Curvature c.
        curvature: T,
        /// Crest position x₀.
        centre: T,
    },
    /// Z = h₀ ((x − c)²/a² − 1): the parabolic bowl of Thacker's oscillation (Thacker, JFM
    /// 107, 1981; SWASHES §4.2.1 with h₀ = 0.5, a = 1, c = 2), below 0 for |x − c| < a.
    Parabola {
        /// h₀, the depth of the bowl's bottom below 0.
        depth: T,
        /// a, the half-width of the bowl at level 0.
        half_width: T,
        /// c, the centre.
        centre: T,
    },
    /// Z = left for x < position, right otherwise.
    Step {
        /// Discontinuity position.
        position: T,
        /// Elevation left of it.
        left: T,
        /// Elevation right of it.
        right: T,
    },
}

impl<T: Real> Topography<T> {
    /// The paper's Z(x) = 0.4 e^{sin x − 1}.
    pub fn paper_sine_exponential() -> Self {
        Topography::SineExponential {
            amplitude: T::from_ratio(2, 5),
        }
    }

    /// The Goutal–Maurel bump Z(x) = 0.2 − 0.05 (x − 10)² on [8, 12], 0 elsewhere.
    pub fn goutal_maurel_bump() -> Self {
        Topography::Bump {
            height: T::from_ratio(1, 5),
            curvature: T::from_ratio(1, 20),
            centre: T::from_int(10),
        }
    }

    /// Z(x).
    pub fn elevation(&self, x: &T) -> T {
        match self {
            Topography::Flat(c) => c.clone(),
            Topography::SineExponential { amplitude } => {
                amplitude.clone() * (x.sin() - T::one()).exp()
            }
            Topography::Bump {
                height,
                curvature,
                centre,
            } => {
                let z = height.clone() - curvature.clone() * (x.clone() - centre).square();
                z.max(T::zero())
            }
            Topography::Parabola {
                depth,
                half_width,
                centre,
            } => {
                let s = (x.clone() - centre) / half_width;
                depth.clone() * (s.square() - T::one())
            }
            Topography::Step {
                position,
                left,
                right,
            } => {
                if x < position {
                    left.clone()
                } else {
                    right.clone()
                }
            }
        }
    }
}
