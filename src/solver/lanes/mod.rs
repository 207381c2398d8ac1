//! The batch kernel on vector lanes: [`EnvelopeCore`]s of many states at
//! once, each the one [`EnvelopeCore::new`] gives for the same state, bit for
//! bit.
//!
//! # Why it is exact
//! IEEE `+ − × ÷ √` and the fused multiply-add are correctly rounded, so a
//! lane given the operations of the scalar path in the same order holds the
//! same bits. [`kernel`] is the scalar production path (the roots of
//! [`crate::solver::cubic`], eq. (dphi) in Bulirsch's form, one Gauss
//! transformation for `K` and both `λ Π`) written on [`value::Lanes`], line
//! for line: both arms of a branch are computed and each lane takes its own;
//! an iteration keeps, in each lane, the values of the step at which that lane
//! stopped. Nothing is contracted into a fused operation the scalar path does
//! not fuse (Rust never contracts on its own). A state outside the production
//! path (`J = 0`, `J = N`, `H` so small that `H²` is not normal, `mc` or a
//! `1 − γ²` below the switches to Carlson's and Heuman's forms) is computed
//! by the scalar path.
//!
//! # Paths
//! [`KernelPath`]: the scalar path, 4 lanes on AVX2 (`pulp`'s `V3`: AVX2 and
//! FMA), 8 lanes on AVX2 as two registers a value (`V3_512b`: two
//! independent chains interleaved, which hides the latency of the divisions
//! and roots), and 8 lanes on AVX-512 (`V4`). [`KernelPath::fastest`] chooses
//! at run time. `pulp` is the maintained crate for this (run-time dispatch
//! and one generic kernel for every instruction set, on stable Rust;
//! `std::simd` is not stable, `wide` chooses its instruction set at compile
//! time, and hand-written intrinsics would be one kernel per set).

mod double_double;
mod kernel;
mod value;

use super::cubic::{Reduced, Roots, H_SQUARE_MIN};
use super::envelope::EnvelopeCore;
use super::error::SolverError;
use super::precession::jacobi::Modulus;
use super::state::Invariants;
use pulp::Simd;
use value::Lanes;

/// The code that evaluates a batch's [`EnvelopeCore`]s.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum KernelPath {
    /// One state at a time: [`EnvelopeCore::new`].
    Scalar,
    /// 4 lanes of AVX2 (with FMA).
    Avx2,
    /// 8 lanes as two AVX2 registers a value: two chains interleaved.
    Avx2Pairs,
    /// 8 lanes of AVX-512.
    Avx512,
}

impl KernelPath {
    /// Every path, slowest first.
    pub const ALL: [KernelPath; 4] = [
        KernelPath::Scalar,
        KernelPath::Avx2,
        KernelPath::Avx2Pairs,
        KernelPath::Avx512,
    ];

    /// The paths this CPU runs.
    pub fn available() -> Vec<KernelPath> {
        KernelPath::ALL
            .into_iter()
            .filter(|path| path.is_available())
            .collect()
    }

    /// Whether this CPU runs the path.
    pub fn is_available(self) -> bool {
        match self {
            KernelPath::Scalar => true,
            #[cfg(target_arch = "x86_64")]
            KernelPath::Avx2 | KernelPath::Avx2Pairs => pulp::x86::V3::try_new().is_some(),
            #[cfg(target_arch = "x86_64")]
            KernelPath::Avx512 => pulp::x86::V4::try_new().is_some(),
            #[cfg(not(target_arch = "x86_64"))]
            _ => false,
        }
    }

    /// The path a batch takes on this CPU: the fastest measured
    /// (`BENCHMARKS.md`) of those it runs.
    pub fn fastest() -> KernelPath {
        [KernelPath::Avx512, KernelPath::Avx2]
            .into_iter()
            .find(|path| path.is_available())
            .unwrap_or(KernelPath::Scalar)
    }

    /// Its name in reports (`scalar`, `avx2`, `avx2-pairs`, `avx512`).
    pub fn name(self) -> &'static str {
        match self {
            KernelPath::Scalar => "scalar",
            KernelPath::Avx2 => "avx2",
            KernelPath::Avx2Pairs => "avx2-pairs",
            KernelPath::Avx512 => "avx512",
        }
    }
}

/// The [`EnvelopeCore`] of each state, by `path`; `None` if this CPU does
/// not run it.
///
/// # Examples
/// ```
/// use swinging_spring::solver::envelope::EnvelopeCore;
/// use swinging_spring::solver::lanes::{envelope_cores, KernelPath};
/// use swinging_spring::solver::Invariants;
/// let states: Vec<_> = (1..=9)
///     .map(|i| Invariants::new(1.0, 0.1 * i as f64, 0.01).unwrap())
///     .collect();
/// let cores = envelope_cores(KernelPath::fastest(), &states).unwrap();
/// for (core, state) in cores.iter().zip(&states) {
///     let single = EnvelopeCore::new(state).unwrap();
///     let core = core.as_ref().unwrap();
///     assert_eq!(core.precession_rad().to_bits(), single.precession_rad().to_bits());
/// }
/// ```
pub fn envelope_cores(
    path: KernelPath,
    states: &[Invariants],
) -> Option<Vec<Result<EnvelopeCore, SolverError>>> {
    let mut cores = Vec::with_capacity(states.len());
    for_each_core(path, states, |_, core| cores.push(core.copied()))?;
    Some(cores)
}

/// Calls `f(i, core of states[i])` for each state in order, by `path`, and
/// returns how many of the cores the vector kernel computed itself (the
/// others take the scalar path); `None`, calling nothing, if this CPU does
/// not run `path`. The batch's form of [`envelope_cores`]: no core is
/// stored, and each is lent (a core is 170 bytes, and moving it through the
/// callback cost a fifth of the batch).
pub fn for_each_core(
    path: KernelPath,
    states: &[Invariants],
    mut f: impl FnMut(usize, Result<&EnvelopeCore, SolverError>),
) -> Option<usize> {
    if !path.is_available() {
        return None;
    }
    let reduced: Vec<Reduced> = states.iter().map(Reduced::new).collect();
    let eligible: Vec<usize> = if path == KernelPath::Scalar {
        Vec::new()
    } else {
        (0..states.len())
            .filter(|&i| on_production_path(&reduced[i]))
            .collect()
    };
    let groups = (!eligible.is_empty()).then(|| {
        let mut groups = Groups::new(&eligible, &reduced, lanes(path));
        run(path, &mut groups);
        groups
    });
    let mut on_lanes = 0;
    let mut next_eligible = eligible.iter().copied().enumerate().peekable();
    for (i, state) in states.iter().enumerate() {
        let vector_core = match (next_eligible.peek(), &groups) {
            (Some(&(slot, row)), Some(groups)) if row == i => {
                next_eligible.next();
                groups.core(slot, state, &reduced[i])
            }
            _ => None,
        };
        match vector_core {
            Some(core) => {
                on_lanes += 1;
                f(i, Ok(&core));
            }
            None => f(i, EnvelopeCore::new(state).as_ref().map_err(Clone::clone)),
        }
    }
    Some(on_lanes)
}

/// How many of `states` the vector kernel of `path` computes itself (the
/// others take the scalar path); `None` if this CPU does not run `path`.
/// For tests and benchmarks: a path that handed every lane back would still
/// give the right numbers.
pub fn rows_on_lanes(path: KernelPath, states: &[Invariants]) -> Option<usize> {
    for_each_core(path, states, |_, _| ())
}

/// Whether the kernel's preconditions hold (`0 < J < N`, `H²` normal); the
/// kernel itself tells the rest of the production path's conditions.
fn on_production_path(reduced: &Reduced) -> bool {
    reduced.j > 0.0 && reduced.n - reduced.j != 0.0 && reduced.h >= H_SQUARE_MIN
}

/// Lanes of a path's vectors.
fn lanes(path: KernelPath) -> usize {
    match path {
        KernelPath::Scalar => 1,
        KernelPath::Avx2 => 4,
        KernelPath::Avx2Pairs | KernelPath::Avx512 => 8,
    }
}

/// The fields [`kernel::group`] returns, in the order they are stored.
const FIELDS: usize = 14;

/// The eligible states as columns padded to whole vectors, and the
/// kernel's answers: for group `g`, field `f`, lane `l`, at
/// `(g · FIELDS + f) · lanes + l`.
struct Groups {
    lanes: usize,
    n: Vec<f64>,
    j: Vec<f64>,
    h: Vec<f64>,
    out: Vec<f64>,
}

impl Groups {
    fn new(eligible: &[usize], reduced: &[Reduced], lanes: usize) -> Groups {
        let padded = eligible.len().div_ceil(lanes) * lanes;
        // The padding repeats the last state (in the domain, its answers unused).
        let column = |f: fn(&Reduced) -> f64| -> Vec<f64> {
            let last = eligible.last().map_or(1.0, |&i| f(&reduced[i]));
            let mut column: Vec<f64> = eligible.iter().map(|&i| f(&reduced[i])).collect();
            column.resize(padded, last);
            column
        };
        Groups {
            lanes,
            n: column(|r| r.n),
            j: column(|r| r.j),
            h: column(|r| r.h),
            out: vec![0.0; padded * FIELDS],
        }
    }

    /// The core of eligible state `slot`, if the kernel covered it.
    #[inline]
    fn core(&self, slot: usize, state: &Invariants, reduced: &Reduced) -> Option<EnvelopeCore> {
        let (group, lane) = (slot / self.lanes, slot % self.lanes);
        let base = group * FIELDS * self.lanes + lane;
        let f = |field: usize| self.out[base + field * self.lanes];
        if f(13) == 0.0 {
            return None;
        }
        let roots = Roots {
            c1_sq: f(0),
            c2_sq: f(1),
            c3_sq: f(2),
            d21: f(3),
            d13: f(4),
            d12: f(5),
            y1: f(6),
            y2: f(7),
        };
        let modulus = Modulus {
            m: f(8),
            mc: f(9),
            k_complete: Some(f(10)),
        };
        let (pi_plus, pi_minus) = (f(11), f(12));
        Some(EnvelopeCore::from_parts(
            state,
            *reduced,
            roots,
            modulus,
            pi_minus - pi_plus,
        ))
    }
}

/// The kernel over every group, on `path`'s instruction set.
fn run(path: KernelPath, groups: &mut Groups) {
    match path {
        KernelPath::Scalar => unreachable!("the scalar path has no groups"),
        #[cfg(target_arch = "x86_64")]
        KernelPath::Avx2 | KernelPath::Avx2Pairs => {
            if let Some(simd) = pulp::x86::V3::try_new() {
                let pairs = path == KernelPath::Avx2Pairs;
                Simd::vectorize(simd, AllGroups { groups, pairs });
            }
        }
        #[cfg(target_arch = "x86_64")]
        KernelPath::Avx512 => {
            if let Some(simd) = pulp::x86::V4::try_new() {
                Simd::vectorize(
                    simd,
                    AllGroups {
                        groups,
                        pairs: false,
                    },
                );
            }
        }
        #[cfg(not(target_arch = "x86_64"))]
        _ => unreachable!("only the scalar path runs here"),
    }
}

/// Every group through the kernel, as `pulp` runs an operation: its
/// `with_simd` is compiled once for each instruction set and inlined whole
/// into the function that enables it (a closure or a function left out of
/// line would call each vector instruction as a function).
struct AllGroups<'a> {
    groups: &'a mut Groups,
    /// On AVX2, two registers a value (`V3_512b`).
    pairs: bool,
}

impl pulp::WithSimd for AllGroups<'_> {
    type Output = ();

    #[inline(always)]
    fn with_simd<S: Simd>(self, simd: S) {
        #[cfg(target_arch = "x86_64")]
        if self.pairs {
            // `pulp` hands `V3_512b`'s operations the `V3` token; the pair
            // type is built from it here (the test folds away per type).
            let any: &dyn std::any::Any = &simd;
            if let Some(&v3) = any.downcast_ref::<pulp::x86::V3>() {
                return run_groups(pulp::x86::V3_512b(v3), self.groups);
            }
        }
        run_groups(simd, self.groups)
    }
}

#[inline(always)]
fn run_groups<S: Simd>(simd: S, groups: &mut Groups) {
    let (n, _) = S::as_simd_f64s(&groups.n);
    let (j, _) = S::as_simd_f64s(&groups.j);
    let (h, _) = S::as_simd_f64s(&groups.h);
    let (out, _) = S::as_mut_simd_f64s(&mut groups.out);
    for (g, fields) in out.chunks_exact_mut(FIELDS).enumerate() {
        let at = |column: &[S::f64s]| Lanes::new(simd, column[g]);
        let r = kernel::group(simd, at(n), at(j), at(h));
        let one = Lanes::splat(simd, 1.0);
        let ok = r.ok.select(one, Lanes::splat(simd, 0.0));
        let values = [
            r.c1_sq, r.c2_sq, r.c3_sq, r.d21, r.d13, r.d12, r.y1, r.y2, r.m, r.mc, r.k, r.pi_plus,
            r.pi_minus, ok,
        ];
        for (slot, value) in fields.iter_mut().zip(values) {
            *slot = value.get();
        }
    }
}
