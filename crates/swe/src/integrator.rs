use core::fmt;
use core::str::FromStr;

/// Time integrator of the semi-discrete scheme dU/dt = L(U).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Default)]
pub enum Integrator {
    /// Explicit Euler, U¹ = U + Δt L(U): the paper's scheme (7).
    #[default]
    Euler,
    /// Heun's SSP-RK2 (Shu & Osher, JCP 77, 1988): U¹ = U + Δt L(U),
    /// U² = ½ U + ½ (U¹ + Δt L(U¹)).
    SspRk2,
    /// Shu–Osher SSP-RK3: U¹ = U + Δt L(U), U² = ¾ U + ¼ (U¹ + Δt L(U¹)),
    /// U³ = ⅓ U + ⅔ (U² + Δt L(U²)).
    SspRk3,
}

impl Integrator {
    /// Every integrator.
    pub const ALL: [Integrator; 3] = [Integrator::Euler, Integrator::SspRk2, Integrator::SspRk3];

    /// Name as parsed: `euler`, `ssp-rk2`, `ssp-rk3`.
    pub fn name(&self) -> &'static str {
        match self {
            Integrator::Euler => "euler",
            Integrator::SspRk2 => "ssp-rk2",
            Integrator::SspRk3 => "ssp-rk3",
        }
    }

    /// Stage coefficients (a, b) of U ← a U⁰ + b (U + Δt L(U)), one pair per stage.
    pub(crate) fn stages(&self) -> &'static [(i64, i64, i64)] {
        // (numerator of a, numerator of b, common denominator)
        match self {
            Integrator::Euler => &[(0, 1, 1)],
            Integrator::SspRk2 => &[(0, 1, 1), (1, 1, 2)],
            Integrator::SspRk3 => &[(0, 1, 1), (3, 1, 4), (1, 2, 3)],
        }
    }
}

impl Integrator {
    /// The time of each stage's evaluation as a fraction (numerator, denominator) of Δt past
    /// t^n: c_0 = 0 and, since a stage U ← a U⁰ + b (U + Δt L(U)) moves its state's time
    /// from c to b (c + 1), c_{k+1} = b_k (c_k + 1). Euler: 0; SSP-RK2: 0, 1; SSP-RK3:
    /// 0, 1, ½. A forced side takes its value at t^n + c_k Δt.
    pub(crate) fn stage_times(&self) -> Vec<(i64, i64)> {
        let mut times = vec![(0, 1)];
        for &(_, fresh, denominator) in &self.stages()[..self.stages().len() - 1] {
            let (num, den) = *times.last().expect("stage 0");
            // b (c + 1) = fresh/denominator · (num + den)/den
            let (n, d) = (fresh * (num + den), denominator * den);
            let g = gcd(n, d);
            times.push((n / g, d / g));
        }
        times
    }
}

/// The greatest common divisor of two positive integers.
fn gcd(a: i64, b: i64) -> i64 {
    if b == 0 {
        a
    } else {
        gcd(b, a % b)
    }
}

impl fmt::Display for Integrator {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
}

impl FromStr for Integrator {
    type Err = String;
    fn from_str(name: &str) -> Result<Self, String> {
        Integrator::ALL
            .into_iter()
            .find(|i| i.name() == name.trim())
            .ok_or_else(|| {
                format!("unknown integrator `{name}` (expected one of: euler, ssp-rk2, ssp-rk3)")
            })
    }
}
