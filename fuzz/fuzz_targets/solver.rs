//! Raw doubles into the solver's public constructors and functions: whatever
//! the bits, validation either refuses them or the results are finite and in
//! range; nothing panics.
//!
//!     cargo +nightly fuzz run solver -- -max_total_time=60
#![no_main]

use libfuzzer_sys::fuzz_target;
use num_complex::Complex64;
use swinging_spring::solver::{Alpha, Amplitudes, Envelope, ExactForms, Invariants};

fn doubles(data: &[u8]) -> Vec<f64> {
    data.chunks_exact(8)
        .map(|c| f64::from_le_bytes(c.try_into().unwrap_or([0; 8])))
        .collect()
}

fn check(env: &Envelope) {
    assert!(env.p.is_finite() && (0.0..=1.0).contains(&env.p), "P = {}", env.p);
    assert!(env.precession_rad.is_finite(), "dphi = {}", env.precession_rad);
    assert!(env.precession_rad.abs() <= std::f64::consts::FRAC_PI_2 + 1e-12);
    assert!(env.c1_sq >= env.c2_sq && env.c2_sq >= env.c3_sq && env.c3_sq >= 0.0);
    if let Some(period) = env.period {
        assert!(period.is_finite() && period > 0.0, "T = {period}");
    }
}

fuzz_target!(|data: &[u8]| {
    let x = doubles(data);
    if x.len() >= 3 {
        if let Ok(inv) = Invariants::new(x[0], x[1], x[2]) {
            let alpha = x.get(3).and_then(|&a| Alpha::new(a).ok()).unwrap_or_default();
            let env = Envelope::new(&inv, alpha).expect("a valid state has an envelope");
            check(&env);
            if let Ok(forms) = ExactForms::new(&inv) {
                let _ = forms;
            }
        }
    }
    // The same doubles mapped into the accepted domain, so that most inputs
    // reach the solver: n log-uniform over the whole range, j/n and h/h_max
    // from 1 down to zero.
    if x.len() >= 3 && x.iter().take(3).all(|v| v.is_finite()) {
        let unit = |v: f64| v.abs().fract();
        let n = 10f64.powf(-100.0 + 200.0 * unit(x[0]));
        let j_rel = (2.0 * unit(x[1]) - 1.0) * 10f64.powf(-330.0 * unit(x[1] * 7.0));
        let j = n * j_rel;
        let h = (2.0 * unit(x[2]) - 1.0) * 10f64.powf(-330.0 * unit(x[2] * 7.0))
            * swinging_spring::solver::h_max(n, j);
        if let Ok(inv) = Invariants::new(n, j, h) {
            let env = Envelope::new(&inv, Alpha::default()).expect("an accepted state has an envelope");
            check(&env);
            ExactForms::new(&inv).expect("an accepted state has the exact forms");
        }
    }
    if x.len() >= 6 {
        let a = Complex64::new(x[0], x[1]);
        let b = Complex64::new(x[2], x[3]);
        let c = Complex64::new(x[4], x[5]);
        if let Ok(amplitudes) = Amplitudes::new(a, b, c) {
            if let Ok(inv) = amplitudes.invariants() {
                let env = Envelope::new(&inv, Alpha::default()).expect("envelope of amplitudes");
                check(&env);
            }
        }
    }
});
