//! The decoders of untrusted request bytes under a seeded mutation harness:
//! valid Arrow IPC streams and JSON batch bodies with bytes flipped, length
//! fields set to huge or negative values, truncated, with messages repeated
//! and reordered. Each case must end in `Ok` or a typed 4xx error, never a
//! panic, and its peak allocation must stay within `decoding_bytes` (what the
//! handler reserves in the memory budget before it decodes: for JSON one
//! `f64` a comma, for Arrow twice the body, plus a constant), measured by the
//! counting global allocator of this test binary.
//!
//! This is CI's stable-Rust counterpart of the coverage-guided `cargo fuzz`
//! targets in `fuzz/` (TESTING.md); it runs in its own binary because the
//! allocator counts every thread's allocations.

mod counting;
mod mutate;
mod seeds;

use counting::{peak_since, PeakScope};
use mutate::{Mutator, Rng};
use seeds::{arrow_seeds, json_seeds, valid_stream, INVARIANTS};
use std::sync::atomic::{AtomicUsize, Ordering};
use std::sync::Mutex;
use swinging_spring::http::internals::ApiError;
use swinging_spring::http::internals::Encoding;
use swinging_spring::http::internals::{decode_states, decoding_bytes};

#[global_allocator]
static ALLOCATOR: counting::Counting = counting::Counting;

/// Cases of each decoder (the floor is 20 000 in all).
const ARROW_CASES: usize = 40_000;
const JSON_CASES: usize = 20_000;

/// The allocator's counts are process-wide: one case at a time.
static SERIAL: Mutex<()> = Mutex::new(());

/// Panics seen by the hook (a decoder that panics and is caught still counts).
static PANICS: AtomicUsize = AtomicUsize::new(0);

fn count_panics() {
    static ONCE: std::sync::Once = std::sync::Once::new();
    ONCE.call_once(|| {
        let previous = std::panic::take_hook();
        std::panic::set_hook(Box::new(move |info| {
            PANICS.fetch_add(1, Ordering::SeqCst);
            previous(info);
        }));
    });
}

/// Decode one body; the peak allocation above the baseline and the result.
/// What a decoder answers: the form (amplitudes or not) and the columns.
type Decoded = Result<(bool, Vec<Vec<f64>>), ApiError>;

fn decode(encoding: Encoding, body: &[u8]) -> (usize, Decoded) {
    let scope = PeakScope::start();
    let result = decode_states(encoding, body);
    (peak_since(&scope), result)
}

/// Whether the case decoded (after its bound and status are checked).
fn check_case(encoding: Encoding, body: &[u8], case: usize, worst: &mut f64) -> bool {
    let (peak, result) = decode(encoding, body);
    let allowed = decoding_bytes(encoding, body) as usize;
    if peak > allowed {
        if let Ok(dir) = std::env::var("SPRING_DECODERS_DUMP") {
            let _ = std::fs::write(format!("{dir}/case-{case}.bin"), body);
        }
    }
    assert!(
        peak <= allowed,
        "case {case} ({encoding:?}, {} bytes): decoding allocated {peak} bytes at its peak, more than {allowed}",
        body.len()
    );
    // The ratio is reported for bodies past the fixed allowance's reach.
    if body.len() >= 2048 {
        *worst = worst.max(peak as f64 / body.len() as f64);
    }
    let decoded = result.is_ok();
    if let Err(e) = result {
        let status = e.status.as_u16();
        assert!(
            (400..500).contains(&status),
            "case {case} ({encoding:?}): a {status} ({:?})",
            e.code
        );
    }
    decoded
}

fn run(encoding: Encoding, seeds: &[Vec<u8>], cases: usize, seed: u64) -> (usize, usize, f64) {
    let _serial = SERIAL.lock().unwrap_or_else(|e| e.into_inner());
    count_panics();
    let panics_before = PANICS.load(Ordering::SeqCst);
    let mut rng = Rng::new(seed);
    let mut ok = 0;
    let mut worst = 0.0f64;
    for (i, seed_body) in seeds.iter().enumerate() {
        // The seeds of the `cargo fuzz` corpora (fuzz/seeds/) are these.
        if let Ok(dir) = std::env::var("SPRING_WRITE_FUZZ_SEEDS") {
            let target = match encoding {
                Encoding::Arrow => "arrow_columns",
                Encoding::Json => "json_columns",
            };
            let _ = std::fs::create_dir_all(format!("{dir}/{target}"));
            let _ = std::fs::write(format!("{dir}/{target}/seed-{i}"), seed_body);
        }
        // Each seed decodes as it was written.
        assert!(
            decode_states(encoding, seed_body).is_ok(),
            "a valid {encoding:?} seed is refused"
        );
    }
    for case in 0..cases {
        let seed_body = &seeds[rng.below(seeds.len())];
        let body = Mutator::new(&mut rng, encoding).mutate(seed_body);
        if check_case(encoding, &body, case, &mut worst) {
            ok += 1;
        }
    }
    let panics = PANICS.load(Ordering::SeqCst) - panics_before;
    (ok, panics, worst)
}

#[test]
fn mutated_arrow_streams_end_in_a_value_or_a_4xx_within_the_allocation_bound() {
    let (ok, panics, worst) = run(Encoding::Arrow, &arrow_seeds(), ARROW_CASES, 0x5eed_a770);
    eprintln!("arrow: {ARROW_CASES} cases, {ok} decoded, worst peak {worst:.2} bytes a byte of bodies of 2 KiB or more");
    assert_eq!(panics, 0, "a decoder panicked (caught or not)");
    assert!(
        ok > 0,
        "some mutations keep the stream valid (the harness reaches the end)"
    );
    assert!(ok < ARROW_CASES, "most mutations break the stream");
}

#[test]
fn mutated_json_bodies_end_in_a_value_or_a_4xx_within_the_allocation_bound() {
    let (ok, panics, worst) = run(Encoding::Json, &json_seeds(), JSON_CASES, 0x5eed_7505);
    eprintln!("json: {JSON_CASES} cases, {ok} decoded, worst peak {worst:.2} bytes a byte of bodies of 2 KiB or more");
    assert_eq!(panics, 0, "a decoder panicked (caught or not)");
    assert!(ok > 0 && ok < JSON_CASES);
}

/// The bodies of the report that led to the guard: a few bytes that declared
/// gigabytes of metadata, and a valid stream whose body length was set huge.
#[test]
fn the_reported_tiny_bodies_are_refused_without_allocating_what_they_declare() {
    let _serial = SERIAL.lock().unwrap_or_else(|e| e.into_inner());
    let mut huge_body = valid_stream(&INVARIANTS, 1, 4, false);
    // The first record batch's bodyLength (an i64 in its flatbuffer) is
    // found by its value: 4 rows × 3 columns, validity and values, padded.
    let frames = mutate::frames(&huge_body);
    let declared = mutate::body_length(&huge_body, frames[1]);
    let (start, end) = mutate::metadata(&huge_body, frames[1]);
    let mut replaced = false;
    for at in start..end - 8 {
        let word = i64::from_le_bytes(huge_body[at..at + 8].try_into().expect("8 bytes"));
        if usize::try_from(word) == Ok(declared) {
            huge_body[at..at + 8].copy_from_slice(&0x07ff_ffff_ffff_ffffi64.to_le_bytes());
            replaced = true;
            break;
        }
    }
    assert!(replaced, "the harness found the batch's bodyLength");
    for body in [
        vec![0x00, 0x1b, 0x00, 0x48],
        vec![0xff, 0xff, 0xff, 0xff, 0xff, 0xff, 0xff, 0x7f],
        huge_body,
    ] {
        let (peak, result) = decode(Encoding::Arrow, &body);
        let error = result.expect_err("refused");
        assert_eq!(error.status.as_u16(), 400, "{body:02x?}");
        assert_eq!(error.code.as_str(), "malformed_arrow");
        assert!(
            peak <= decoding_bytes(Encoding::Arrow, &body) as usize,
            "{peak} bytes for a body of {}",
            body.len()
        );
    }
}

/// The bound is what the handler reserves before it decodes, so a bound far
/// above the peak refuses batches that would fit in the budget: for large
/// valid bodies (where the fixed allowance no longer dominates) it stays
/// within twice the measured peak.
#[test]
fn a_large_valid_body_is_bounded_within_twice_its_peak() {
    let _serial = SERIAL.lock().unwrap_or_else(|e| e.into_inner());
    for (encoding, body) in [
        (Encoding::Json, seeds::densest_json(100_000)),
        (Encoding::Arrow, valid_stream(&INVARIANTS, 4, 25_000, false)),
    ] {
        let (peak, result) = decode(encoding, &body);
        let (_, columns) = result.expect("a valid body decodes");
        assert_eq!(columns[0].len(), 100_000, "{encoding:?}");
        let bound = decoding_bytes(encoding, &body) as usize;
        assert!(
            peak <= bound && bound <= 2 * peak,
            "{encoding:?}, {} bytes: peak {peak}, bound {bound}",
            body.len()
        );
    }
}
