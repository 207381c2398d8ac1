//! Seeded mutations of valid bodies: byte flips, length fields set to huge
//! or negative values, truncations, repeated, dropped and reordered Arrow
//! messages, and JSON-shaped insertions.

#![allow(dead_code)] // each test binary that includes it uses a part of it

use swinging_spring::http::internals::Encoding;

/// splitmix64: a small seeded generator, so that every run tries the same cases.
pub struct Rng(u64);

impl Rng {
    pub fn new(seed: u64) -> Self {
        Rng(seed)
    }
    pub fn next(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9e37_79b9_7f4a_7c15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
        z ^ (z >> 31)
    }
    /// Uniform in `0..n` (`n > 0`).
    pub fn below(&mut self, n: usize) -> usize {
        (self.next() % n as u64) as usize
    }
}

/// The byte ranges of an encapsulated Arrow stream's messages (length
/// prefix, metadata and body), read with arrow-ipc's own flatbuffer accessors;
/// the end-of-stream marker is not a message.
pub fn frames(stream: &[u8]) -> Vec<(usize, usize)> {
    let mut out = Vec::new();
    let mut at = 0;
    while at + 4 <= stream.len() {
        let (start, end) = metadata(stream, (at, stream.len()));
        if end <= start || end > stream.len() {
            break;
        }
        let body = arrow_ipc::root_as_message(&stream[start..end])
            .expect("a valid seed")
            .bodyLength() as usize;
        out.push((at, end + body));
        at = end + body;
    }
    out
}

/// The metadata of a message frame (from [`frames`]): after the length, which
/// follows the continuation marker (or, in streams before Arrow 0.15, is first).
pub fn metadata(stream: &[u8], frame: (usize, usize)) -> (usize, usize) {
    let word = |at: usize| i32::from_le_bytes(stream[at..at + 4].try_into().expect("4 bytes"));
    let at = frame.0;
    let (prefix, len) = if word(at) == -1 {
        (8, word(at + 4))
    } else {
        (4, word(at))
    };
    (at + prefix, at + prefix + len.max(0) as usize)
}

/// The body length a message frame declares.
pub fn body_length(stream: &[u8], frame: (usize, usize)) -> usize {
    frame.1 - metadata(stream, frame).1
}

const HUGE_I32: [i32; 6] = [i32::MAX, -1, i32::MIN, 0x7fff_fff0, 0x4800_1b00, -8];
const HUGE_I64: [i64; 7] = [
    i64::MAX,
    -1,
    i64::MIN,
    1 << 40,
    0x07ff_ffff_ffff_ffff,
    1 << 31,
    -4096,
];
const JSON_PIECES: [&str; 14] = [
    "1e999",
    "-0",
    "null",
    "[",
    "]",
    "{",
    "}",
    ",",
    "\"n\":",
    "\"x\"",
    "1.7976931348623157e309",
    "99999999999999999999999999999999",
    "[[1]]",
    "\u{0}",
];

/// Applies one to three mutations to a seed.
pub struct Mutator<'r> {
    rng: &'r mut Rng,
    encoding: Encoding,
}

impl<'r> Mutator<'r> {
    pub fn new(rng: &'r mut Rng, encoding: Encoding) -> Self {
        Mutator { rng, encoding }
    }

    pub fn mutate(mut self, seed: &[u8]) -> Vec<u8> {
        let mut body = seed.to_vec();
        let frames = match self.encoding {
            Encoding::Arrow => frames(seed),
            Encoding::Json => Vec::new(),
        };
        let count = 1 + self.rng.below(3);
        for _ in 0..count {
            self.once(&mut body, seed, &frames);
        }
        body
    }

    fn once(&mut self, body: &mut Vec<u8>, seed: &[u8], frames: &[(usize, usize)]) {
        if body.is_empty() {
            body.extend_from_slice(seed);
            return;
        }
        let arrow = self.encoding == Encoding::Arrow;
        let kinds = if arrow { 9 } else { 6 };
        match self.rng.below(kinds) {
            0 => {
                let at = self.rng.below(body.len());
                body[at] ^= 1 + self.rng.below(255) as u8;
            }
            1 => {
                let at = self.rng.below(body.len() + 1);
                body.truncate(at);
            }
            2 => {
                let at = self.aligned(body.len(), 4);
                let value = HUGE_I32[self.rng.below(HUGE_I32.len())];
                put(body, at, &value.to_le_bytes());
            }
            3 => {
                let at = self.aligned(body.len(), 8);
                let value = HUGE_I64[self.rng.below(HUGE_I64.len())];
                put(body, at, &value.to_le_bytes());
            }
            4 => {
                // A span repeated in place.
                let start = self.rng.below(body.len());
                let end = (start + 1 + self.rng.below(64)).min(body.len());
                let span = body[start..end].to_vec();
                body.splice(end..end, span);
            }
            5 if !arrow => {
                let piece = JSON_PIECES[self.rng.below(JSON_PIECES.len())];
                let at = self.rng.below(body.len() + 1);
                body.splice(at..at, piece.bytes());
            }
            5 => {
                // A message's metadata length set huge or negative.
                if let Some(&frame) = self.pick(frames) {
                    let value = HUGE_I32[self.rng.below(HUGE_I32.len())];
                    put(body, metadata(seed, frame).0 - 4, &value.to_le_bytes());
                }
            }
            6 => {
                // A message repeated (a second schema, a batch twice).
                if let Some(&(start, end)) = self.pick(frames) {
                    let message = seed[start..end].to_vec();
                    let at = self.rng.below(body.len() + 1);
                    body.splice(at..at, message);
                }
            }
            7 => {
                // Two messages swapped, or one dropped.
                if frames.len() >= 2 && frames.last().is_some_and(|f| f.1 <= body.len()) {
                    let a = self.rng.below(frames.len());
                    let b = self.rng.below(frames.len());
                    let mut out = Vec::with_capacity(body.len());
                    out.extend_from_slice(&body[..frames[0].0]);
                    for (i, &(s, e)) in frames.iter().enumerate() {
                        let (s, e) = if i == a {
                            frames[b]
                        } else if i == b && a != b {
                            frames[a]
                        } else {
                            (s, e)
                        };
                        if !(a == b && i == a) {
                            out.extend_from_slice(&body[s..e]);
                        }
                    }
                    let tail = frames.last().map_or(body.len(), |f| f.1);
                    out.extend_from_slice(&body[tail..]);
                    *body = out;
                }
            }
            _ => {
                // A word inside a message's metadata (the flatbuffer: body
                // length, buffer offsets and lengths, node lengths) set huge.
                if let Some(&frame) = self.pick(frames) {
                    let (start, end) = metadata(seed, frame);
                    if end > start + 8 && end <= body.len() {
                        let at = start + 8 * self.rng.below((end - start) / 8);
                        let value = HUGE_I64[self.rng.below(HUGE_I64.len())];
                        put(body, at, &value.to_le_bytes());
                    }
                }
            }
        }
    }

    fn aligned(&mut self, len: usize, to: usize) -> usize {
        let at = self.rng.below(len.max(1));
        if self.rng.below(4) == 0 {
            at
        } else {
            at - at % to
        }
    }

    fn pick<'f>(&mut self, frames: &'f [(usize, usize)]) -> Option<&'f (usize, usize)> {
        (!frames.is_empty()).then(|| &frames[self.rng.below(frames.len())])
    }
}

/// Overwrite `bytes` at `at`, as far as the body reaches.
fn put(body: &mut [u8], at: usize, bytes: &[u8]) {
    for (i, b) in bytes.iter().enumerate() {
        if let Some(slot) = body.get_mut(at + i) {
            *slot = *b;
        }
    }
}
