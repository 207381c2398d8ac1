//! The analytic solution of the three-wave equations from arbitrary initial
//! amplitudes: `|C|²` from eq. (Jsoln), the phases `ξ, η` from the incomplete
//! elliptic integral of the third kind, eq. (xixi01), and the phase of `C`
//! from eq. (zeta).
//!
//! # Formula
//! With `s(t) = s₀ + ν√N t`:
//! - `|C|² = C3² + (C2²−C3²) sn²s`; `|A|² = A2²(1 − γ+² sn²s)`, `|B|² = B2²(1 − γ−² sn²s)`
//!   (for `J ≥ 0`; for `J < 0` the roles of `A` and `B` swap);
//! - `ξ = ξ₀ − λ+ (Π(s; γ+²) − Π(s₀; γ+²))`, likewise `η` with `λ−, γ−²`
//!   (signs of `H` carried by `λ`), `Π(s + 2K) = Π(s) + 2Π(γ²|m)`;
//! - `C = e^{i(ξ+η)} (H − i q)/(|A||B|)` with `q = Im(A B C*) = ½ d|C|²/dt
//!   = (C2²−C3²) ν√N sn cn dn`, which is eq. (zeta) written without angles.
//!
//! `s₀` is chosen so that `|C(0)|²` and the sign of `d|C|²/dt = 2 Im(A B C*)`
//! match the given amplitudes, which need not be at a turning point.
//!
//! # Special cases
//! - `H = 0`: an amplitude passes through zero, where its phase is undefined;
//!   the solution is written with signed Jacobi functions, `A ∝ dn s`,
//!   `B ∝ cn s`, `C ∝ sn s` (for `J > 0`), constant phasors with
//!   `u_C = −i u_A u_B`, and the unwrapped `φ` jumps by `+π/2` (`J > 0`) at each
//!   zero of `B`, the limit `h → 0⁺` of the smooth solution.
//! - `J = H = 0` (homoclinic): `sn → tanh`, `cn, dn → sech`; at `A = B = 0` the
//!   vertical oscillation is stationary.
//! - `P = 0`: `|C|` constant, phases rotate uniformly (the same formula, `m = 0`).
//! - `|J| = N` (conical): `B = C = 0` (or `A = C = 0`), `A` constant.

use crate::elliptic::{lambda_pi, EllipticError, JacobiElliptic, JacobiValues};
use crate::solver::cubic::{pow2, roots, Reduced, Roots};
use crate::solver::precession::jacobi::{wave_constants, Modulus, WaveConstants};
use crate::solver::state::Amplitudes;
use crate::solver::SolverError;
use num_complex::Complex64;
use std::f64::consts::PI;

/// The three amplitudes at one time, and the unwrapped azimuth `φ = ½(ξ − η)`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ThreeWavePoint {
    /// `A(t)`.
    pub a: Complex64,
    /// `B(t)`.
    pub b: Complex64,
    /// `C(t)`.
    pub c: Complex64,
    /// `φ(t)`, continuous in `t`.
    pub phi: f64,
}

/// The analytic solution from one initial condition, ready to be sampled.
#[derive(Debug, Clone)]
pub struct AnalyticThreeWave {
    /// `t′ = t · 2^q`, amplitudes `× 2^q` back to the user's units.
    scale: f64,
    kind: Kind,
}

#[derive(Debug, Clone)]
enum Kind {
    /// `H ≠ 0`.
    Regular(Box<Regular>),
    /// `H = 0`, not homoclinic.
    ZeroH(Box<ZeroH>),
    /// `J = H = 0`, moving along the homoclinic orbit.
    Homoclinic(Homoclinic),
    /// Constant amplitudes (`A = B = 0`: the vertical oscillation).
    Stationary(Amplitudes),
}

/// The initial condition in the units of [`Reduced`] (`N ∈ [1, 4)`), and what
/// every variant derives from it.
struct Start {
    /// `2^q`: amplitudes scale as `√N = 2^q`, time as `2^{−q}`.
    scale: f64,
    reduced: Reduced,
    roots: Roots,
    /// `J` and `H` as given (their signs and zeros choose the variant).
    j: f64,
    h: f64,
    /// `A(0)`, `B(0)`, `C(0)` divided by `scale`.
    a: Complex64,
    b: Complex64,
    c: Complex64,
    /// `ds/dt = ν√N = √(C1² − C3²)`.
    omega: f64,
    /// `|C(0)|²`.
    c_sq: f64,
    /// `q = Im(A B C*) = ½ d|C|²/dt` at `t = 0`.
    q: f64,
}

impl Start {
    fn new(initial: &Amplitudes) -> Result<Start, SolverError> {
        let inv = initial.invariants()?;
        let (j, h) = (inv.j(), inv.h());
        let reduced = Reduced::new(&inv);
        let scale = pow2(reduced.q);
        let (a, b, c) = (
            initial.a() / scale,
            initial.b() / scale,
            initial.c() / scale,
        );
        let roots = roots(&reduced);
        Ok(Start {
            scale,
            omega: roots.d13.sqrt(),
            reduced,
            roots,
            j,
            h,
            a,
            b,
            c,
            c_sq: c.norm_sqr(),
            q: (a * b * c.conj()).im,
        })
    }

    /// `A` is the larger of `|A|`, `|B|` (`J ≥ 0`): the `+` side of eq. (dphi).
    fn a_is_big(&self) -> bool {
        self.j >= 0.0
    }
}

/// One of `|A|`, `|B|` in the regular case.
#[derive(Debug, Clone, Copy)]
struct Wave {
    constants: WaveConstants,
    /// `2 Π(γ² | m)`, the increment of `Π` over a period `2K`.
    pi_period: f64,
    /// `Π(s₀; γ²)`.
    pi_init: f64,
    /// The initial phase.
    phase0: f64,
}

/// `H ≠ 0`: `|C|²` from eq. (Jsoln), the phases from eq. (xixi01).
#[derive(Debug, Clone)]
struct Regular {
    jacobi: JacobiElliptic,
    omega: f64,
    s_init: f64,
    d21: f64,
    h: f64,
    /// `A` (index 0) and `B` (index 1).
    waves: [Wave; 2],
}

/// `H = 0`, `J ≠ 0`: signed Jacobi functions, constant phasors.
#[derive(Debug, Clone)]
struct ZeroH {
    jacobi: JacobiElliptic,
    /// `K(m)`.
    quarter_period: f64,
    omega: f64,
    s_init: f64,
    /// `√N_big`, `√N_small`.
    root_big: f64,
    root_small: f64,
    /// Phasors of the big and small amplitude; `u_C = −i u_big u_small`.
    u_big: Complex64,
    u_small: Complex64,
    /// `A` is the big amplitude (`J > 0`).
    a_is_big: bool,
}

/// `J = H = 0` off the stationary point: `tanh` and `sech`.
#[derive(Debug, Clone, Copy)]
struct Homoclinic {
    omega: f64,
    s_init: f64,
    root: f64,
    u_a: Complex64,
    u_b: Complex64,
}

impl AnalyticThreeWave {
    /// Prepare the solution from validated amplitudes.
    pub fn new(initial: &Amplitudes) -> Result<AnalyticThreeWave, SolverError> {
        let start = Start::new(initial)?;
        let waves = wave_constants(&start.reduced, &start.roots);
        // H so small that 1 − γ² underflows behaves as H = 0 to all digits.
        let kind = if start.h != 0.0 && waves.iter().all(|w| w.nc > 0.0) {
            Kind::Regular(Box::new(Regular::new(&start, waves)?))
        } else if start.j == 0.0 {
            match Homoclinic::new(&start) {
                Some(homoclinic) => Kind::Homoclinic(homoclinic),
                None => Kind::Stationary(*initial),
            }
        } else {
            Kind::ZeroH(Box::new(ZeroH::new(&start)?))
        };
        Ok(AnalyticThreeWave {
            scale: start.scale,
            kind,
        })
    }

    /// The amplitudes at time `t` (the user's units).
    pub fn at(&self, t: f64) -> Result<ThreeWavePoint, EllipticError> {
        let tr = t * self.scale;
        let s = self.scale;
        let point = match &self.kind {
            Kind::Regular(r) => r.at(tr)?,
            Kind::ZeroH(z) => z.at(tr),
            Kind::Homoclinic(hc) => hc.at(tr),
            Kind::Stationary(amps) => {
                return Ok(ThreeWavePoint {
                    a: amps.a(),
                    b: amps.b(),
                    c: amps.c(),
                    phi: 0.5 * (amps.a().arg() - amps.b().arg()),
                })
            }
        };
        Ok(ThreeWavePoint {
            a: point.a * s,
            b: point.b * s,
            c: point.c * s,
            phi: point.phi,
        })
    }
}

/// `F(φ | m)` for the amplitude `φ ∈ [0, π/2]` of a point with
/// `sn² = sin²φ = x2` and `|sn cn dn| = |q|/scale`. Near `φ = π/2` (a turning
/// point of `|C|²` at `C2²`) `cos²φ` is taken from `q` rather than from `1 − x2`,
/// which would leave it with the rounding of `|C|²` and put the argument
/// `O(√ε)` off the turning point.
fn amplitude_argument(x2: f64, q: f64, scale: f64, m: f64, mc: f64) -> Result<f64, EllipticError> {
    let x2 = x2.clamp(0.0, 1.0);
    let cos2 = if x2 <= 0.5 {
        1.0 - x2
    } else {
        let dn = (mc + m * (1.0 - x2)).sqrt(); // √(1 − m sn²)
        let cn = q.abs() / (scale * x2.sqrt() * dn);
        (cn * cn).min(0.5)
    };
    crate::elliptic::incomplete_f(x2, cos2, mc)
}

/// `s₀` with `sn² s₀ = (|C₀|² − C3²)/(C2² − C3²)` on the branch where
/// `d(sn²)/ds` has the sign of `q = Im(A B C*)`: `[0, K]` rising, `(K, 2K)` falling.
fn initial_argument(
    jacobi: &JacobiElliptic,
    above_c3: f64,
    d21: f64,
    q: f64,
    omega: f64,
    mc: f64,
) -> Result<f64, EllipticError> {
    if d21 == 0.0 {
        return Ok(0.0);
    }
    let k = jacobi.quarter_period();
    let base = amplitude_argument(above_c3 / d21, q, d21 * omega, jacobi.m(), mc)?.min(k);
    Ok(if q >= 0.0 { base } else { 2.0 * k - base })
}

fn unit(z: Complex64) -> Complex64 {
    let r = z.norm();
    if r > 0.0 && r.is_finite() {
        z / r
    } else {
        Complex64::new(1.0, 0.0)
    }
}

/// The Jacobi functions at `s`, with the reduction `s = 2kK + r` kept for `Π`.
struct Reduction {
    /// `k`, the number of half periods `2K` in `s − r`.
    half_periods: f64,
    r_sign: f64,
    /// `sn, cn, dn` at `|r| ≤ K`.
    at_r: JacobiValues,
    /// `F(am |r|)`-part `R_F(cn², dn², 1)`, shared by both waves.
    rf: f64,
}

impl Reduction {
    fn new(jacobi: &JacobiElliptic, s: f64) -> Result<Reduction, EllipticError> {
        let (half_periods, r) = jacobi.reduce(s);
        let at_r = jacobi.eval(r.abs());
        let rf = ellip::elliprf(at_r.cn * at_r.cn, at_r.dn * at_r.dn, 1.0)?;
        Ok(Reduction {
            half_periods,
            r_sign: if r < 0.0 { -1.0 } else { 1.0 },
            at_r,
            rf,
        })
    }

    /// `(sn, cn, dn)` at `s` itself: `sn(s) = (−1)^k sn(r)`, `cn(s) = (−1)^k cn(r)`.
    fn at_s(&self) -> (f64, f64, f64) {
        let flip = if self.half_periods % 2.0 != 0.0 {
            -1.0
        } else {
            1.0
        };
        (
            flip * self.r_sign * self.at_r.sn,
            flip * self.at_r.cn,
            self.at_r.dn,
        )
    }

    /// `Π(s; γ²)` by `Π(s + 2K) = Π(s) + 2Π(γ²)` and oddness; the incomplete
    /// part `sn R_F + (n/3) sn³ R_J(cn², dn², 1, p)` with `p = (1 − n) + n cn²`
    /// (DLMF 19.25.14).
    fn pi(&self, wave: &Wave) -> Result<f64, EllipticError> {
        let v = &self.at_r;
        let constants = &wave.constants;
        let inc = if v.sn == 0.0 {
            0.0
        } else {
            let p = constants.nc + constants.gamma_sq * v.cn * v.cn;
            let third = if constants.gamma_sq == 0.0 {
                0.0
            } else {
                constants.gamma_sq / 3.0
                    * v.sn
                    * v.sn
                    * v.sn
                    * ellip::elliprj(v.cn * v.cn, v.dn * v.dn, 1.0, p)?
            };
            v.sn * self.rf + third
        };
        Ok(self.half_periods * wave.pi_period + self.r_sign * inc)
    }
}

/// `Π(s; γ²)` for any real `s`.
fn pi_at(jacobi: &JacobiElliptic, wave: &Wave, s: f64) -> Result<f64, EllipticError> {
    Reduction::new(jacobi, s)?.pi(wave)
}

impl Wave {
    /// The wave with `constants` and initial phase `phase0`, its `Π` counted
    /// from `s_init`.
    fn new(
        jacobi: &JacobiElliptic,
        constants: WaveConstants,
        phase0: f64,
        mc: f64,
        s_init: f64,
    ) -> Result<Wave, EllipticError> {
        let k = jacobi.quarter_period();
        let pi_period = 2.0 * lambda_pi(1.0, constants.gamma_sq, constants.nc, mc, k)?;
        let mut wave = Wave {
            constants,
            pi_period,
            pi_init: 0.0,
            phase0,
        };
        wave.pi_init = pi_at(jacobi, &wave, s_init)?;
        Ok(wave)
    }
}

impl Regular {
    /// `H ≠ 0`, with `1 − γ² > 0` on both sides (`waves`, `+` then `−`).
    fn new(start: &Start, waves: [WaveConstants; 2]) -> Result<Regular, EllipticError> {
        let r = &start.roots;
        let modulus = Modulus::new(r)?;
        let jacobi = JacobiElliptic::with_complement(modulus.m, modulus.mc)?;
        let above_c3 = start.c_sq - r.c3_sq;
        let s_init = initial_argument(&jacobi, above_c3, r.d21, start.q, start.omega, modulus.mc)?;
        let [plus, minus] = waves;
        let (wave_a, wave_b) = if start.a_is_big() {
            (plus, minus)
        } else {
            (minus, plus)
        };
        let wave_a = Wave::new(&jacobi, wave_a, start.a.arg(), modulus.mc, s_init)?;
        let wave_b = Wave::new(&jacobi, wave_b, start.b.arg(), modulus.mc, s_init)?;
        let scale = start.scale;
        Ok(Regular {
            omega: start.omega,
            s_init,
            d21: r.d21,
            h: start.h / (scale * scale * scale),
            waves: [wave_a, wave_b],
            jacobi,
        })
    }

    fn at(&self, t: f64) -> Result<ThreeWavePoint, EllipticError> {
        let s = self.s_init + self.omega * t;
        let reduction = Reduction::new(&self.jacobi, s)?;
        let (sn, cn, dn) = reduction.at_s();
        let mut phases = [0.0; 2];
        let mut moduli = [0.0; 2];
        for (i, w) in self.waves.iter().enumerate() {
            let pi = reduction.pi(w)?;
            // λ carries |H|; the sign of H turns the phase the other way.
            let constants = &w.constants;
            phases[i] = w.phase0 - self.h.signum() * constants.lambda * (pi - w.pi_init);
            let p = constants.nc + constants.gamma_sq * cn * cn;
            moduli[i] = (constants.to_c3 * p).sqrt();
        }
        let a = Complex64::from_polar(moduli[0], phases[0]);
        let b = Complex64::from_polar(moduli[1], phases[1]);
        let q = self.d21 * self.omega * sn * cn * dn;
        let c = Complex64::from_polar(1.0, phases[0] + phases[1]) * Complex64::new(self.h, -q)
            / (moduli[0] * moduli[1]);
        Ok(ThreeWavePoint {
            a,
            b,
            c,
            phi: 0.5 * (phases[0] - phases[1]),
        })
    }
}

impl ZeroH {
    /// `H = 0`, `J ≠ 0`: `C3² = 0`, `C2² = N_small`, `ν√N = √N_big`.
    fn new(start: &Start) -> Result<ZeroH, EllipticError> {
        let modulus = Modulus::new(&start.roots)?;
        let jacobi = JacobiElliptic::with_complement(modulus.m, modulus.mc)?;
        let k = jacobi.quarter_period();
        let reduced = &start.reduced;
        let n_small = 0.5 * (reduced.n - reduced.j); // C2² when H = 0
        let n_big = 0.5 * (reduced.n + reduced.j);
        let a_is_big = start.a_is_big();
        let (big0, small0) = if a_is_big {
            (start.a, start.b)
        } else {
            (start.b, start.a)
        };
        let root_small = n_small.sqrt();
        let s_init = if n_small == 0.0 {
            0.0
        } else {
            let (x2, q) = (start.c_sq / n_small, start.q);
            let base = amplitude_argument(x2, q, n_small * start.omega, modulus.m, modulus.mc)?;
            let base = base.min(k);
            if q >= 0.0 {
                base
            } else {
                -base
            }
        };
        let v = jacobi.eval(s_init);
        let u_big = unit(big0);
        // The small amplitude's phasor from whichever of it or C is larger.
        let u_small = if root_small == 0.0 {
            Complex64::new(1.0, 0.0)
        } else if small0.norm() >= start.c.norm() {
            unit(small0 / v.cn)
        } else {
            // C = u_C √N_small sn, u_C = −i u_big u_small.
            unit(Complex64::i() * start.c / (v.sn * u_big))
        };
        Ok(ZeroH {
            jacobi,
            quarter_period: k,
            omega: start.omega,
            s_init,
            root_big: n_big.sqrt(),
            root_small,
            u_big,
            u_small,
            a_is_big,
        })
    }

    fn at(&self, t: f64) -> ThreeWavePoint {
        let s = self.s_init + self.omega * t;
        let v = self.jacobi.eval(s);
        let big = self.u_big * (self.root_big * v.dn);
        let small = self.u_small * (self.root_small * v.cn);
        let c = -Complex64::i() * self.u_big * self.u_small * (self.root_small * v.sn);
        // Zeros of cn at s = (2j+1)K crossed since s₀: each turns the small
        // amplitude's phase by −π (the h → 0⁺ limit).
        let k = self.quarter_period;
        let count = |x: f64| ((x - k) / (2.0 * k)).floor();
        let crossings = count(s) - count(self.s_init);
        let small_phase = self.u_small.arg() - PI * crossings;
        let big_phase = self.u_big.arg();
        let (a, b, phi) = if self.a_is_big {
            (big, small, 0.5 * (big_phase - small_phase))
        } else {
            (small, big, 0.5 * (small_phase - big_phase))
        };
        ThreeWavePoint { a, b, c, phi }
    }
}

impl Homoclinic {
    /// `J = H = 0`: `|C|² = (N/2) tanh² s`; `None` where the motion is
    /// stationary (`|C|² = N/2` or `A = B = 0`).
    fn new(start: &Start) -> Option<Homoclinic> {
        let root = (0.5 * start.reduced.n).sqrt();
        let s0 = (start.c.norm() / root).min(1.0);
        if s0 >= 1.0 || (start.a.norm() == 0.0 && start.b.norm() == 0.0) {
            return None;
        }
        let base = s0.atanh();
        let s_init = if start.q >= 0.0 { base } else { -base };
        let sech = 1.0 / s_init.cosh();
        let u_a = start.a / (root * sech);
        let u_b = start.b / (root * sech);
        Some(Homoclinic {
            omega: start.omega,
            s_init,
            root,
            u_a: u_a / u_a.norm(),
            u_b: u_b / u_b.norm(),
        })
    }

    fn at(&self, t: f64) -> ThreeWavePoint {
        let s = self.s_init + self.omega * t;
        let sech = 1.0 / s.cosh();
        ThreeWavePoint {
            a: self.u_a * (self.root * sech),
            b: self.u_b * (self.root * sech),
            c: -Complex64::i() * self.u_a * self.u_b * (self.root * s.tanh()),
            phi: 0.5 * (self.u_a.arg() - self.u_b.arg()),
        }
    }
}
