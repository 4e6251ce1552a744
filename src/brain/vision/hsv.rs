//! RGB → HSV in OpenCV's 8-bit convention (H in 0..180, S and V in 0..=255,
//! integer arithmetic with 12-bit fixed-point divisions), so that masks can
//! be compared pixel for pixel with `cv2.cvtColor(..., COLOR_RGB2HSV)` and
//! `cv2.inRange`.

use image::{GrayImage, RgbImage};
use std::sync::OnceLock;
use std::sync::atomic::{AtomicU64, Ordering};

const SHIFT: u32 = 12;
const HALF: i32 = 1 << (SHIFT - 1);

/// `n / d` rounded half to even (OpenCV's cvRound on the exact quotient).
const fn div_round_even(n: i64, d: i64) -> i32 {
    let (q, r) = (n / d, n % d);
    (if 2 * r > d || (2 * r == d && q % 2 == 1) {
        q + 1
    } else {
        q
    }) as i32
}

/// Fixed-point reciprocal tables, built as OpenCV builds them, at compile time.
const fn tables() -> ([i32; 256], [i32; 256]) {
    let mut sdiv = [0; 256];
    let mut hdiv = [0; 256];
    let mut i = 1;
    while i < 256 {
        sdiv[i] = div_round_even(255 << SHIFT, i as i64);
        hdiv[i] = div_round_even(180 << SHIFT, 6 * i as i64);
        i += 1;
    }
    (sdiv, hdiv)
}

const SDIV: [i32; 256] = tables().0;
const HDIV: [i32; 256] = tables().1;

/// One pixel's (H, S, V).
#[inline]
pub fn rgb_to_hsv(r: u8, g: u8, b: u8) -> [u8; 3] {
    let (r, g, b) = (r as i32, g as i32, b as i32);
    let v = r.max(g).max(b);
    let diff = v - r.min(g).min(b);
    let s = (diff * SDIV[v as usize] + HALF) >> SHIFT;
    let h = if v == r {
        g - b
    } else if v == g {
        b - r + 2 * diff
    } else {
        r - g + 4 * diff
    };
    let mut h = (h * HDIV[diff as usize] + HALF) >> SHIFT;
    if h < 0 {
        h += 180;
    }
    [h as u8, s as u8, v as u8]
}

/// An inclusive HSV box, as `cv2.inRange(hsv, lower, upper)`; except that a
/// hue interval with `lower[0] > upper[0]` wraps around the hue circle
/// (`h >= lower[0] || h <= upper[0]`), as red needs (where `inRange` would
/// match nothing).
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct HsvRange {
    pub lower: [u8; 3],
    pub upper: [u8; 3],
}

impl HsvRange {
    #[inline]
    pub fn contains(&self, hsv: [u8; 3]) -> bool {
        let hue = if self.lower[0] <= self.upper[0] {
            self.lower[0] <= hsv[0] && hsv[0] <= self.upper[0]
        } else {
            self.lower[0] <= hsv[0] || hsv[0] <= self.upper[0]
        };
        hue && (1..3).all(|i| self.lower[i] <= hsv[i] && hsv[i] <= self.upper[i])
    }

    /// Whether an RGB pixel's HSV lies in the box; skips the hue when value
    /// or saturation already rule the pixel out.
    #[inline]
    pub fn contains_rgb(&self, r: u8, g: u8, b: u8) -> bool {
        let v = r.max(g).max(b);
        if v < self.lower[2] || v > self.upper[2] {
            return false;
        }
        self.contains(rgb_to_hsv(r, g, b))
    }
}

/// An exact lookup table for one [`HsvRange`]: one bit per 24-bit RGB
/// colour, filled 64 colours at a time the first time one of them is looked
/// up, and shared by every thread of the process. A frame holds a few
/// thousand distinct colours, so a process computes the HSV of a few
/// hundred thousand colours, not all 16.7 million (which took 50–65 ms a
/// range, a tenth of an episode's CPU); classifying a pixel costs two
/// memory reads. The bits are kept in blocks of 16 × 16 × 16 colours (512
/// bytes), made on first use: the colours of a rendered scene lie along the
/// shading and anti-aliasing between a few surface colours, near each other
/// in all three channels, so only the blocks they fall in take memory
/// (slabs of one red level, half the greens and every blue took five times
/// as much: 2.9 MB against 0.6 in a 3-throw game).
pub struct ColourTable {
    range: HsvRange,
    /// The bits of block `k` (colours whose channels' high nibbles make
    /// `k = r >> 4 << 8 | g >> 4 << 4 | b >> 4`), once one of its words is
    /// filled; bit `j` of word `j >> 6` is the colour whose low nibbles
    /// make `j = (r & 15) << 8 | (g & 15) << 4 | (b & 15)`.
    blocks: Vec<OnceLock<Box<Block>>>,
    /// Bit `w` of word `w >> 6`: whether word `w` of the bits (block
    /// `w >> 6`, its word `w & 63`) is filled.
    filled: Vec<AtomicU64>,
}

/// The 4096 colours' bits of one block.
type Block = [AtomicU64; BLOCK_WORDS];

/// Words of a block: 4096 colours, 64 a word.
const BLOCK_WORDS: usize = 64;
/// Blocks in all: 16 high nibbles a channel.
const BLOCKS: usize = 1 << 12;

/// The word holding colour (r, g, b), numbered as `filled` numbers them,
/// and the colour's bit in it.
#[inline]
fn word_and_bit(r: u8, g: u8, b: u8) -> (usize, u32) {
    let (r, g, b) = (r as usize, g as usize, b as usize);
    let block = (r >> 4) << 8 | (g >> 4) << 4 | b >> 4;
    let j = (r & 15) << 8 | (g & 15) << 4 | (b & 15);
    (block * BLOCK_WORDS + (j >> 6), (j & 63) as u32)
}

impl ColourTable {
    fn new(range: &HsvRange) -> ColourTable {
        ColourTable {
            range: *range,
            blocks: (0..BLOCKS).map(|_| OnceLock::new()).collect(),
            filled: (0..BLOCKS * BLOCK_WORDS / 64)
                .map(|_| AtomicU64::new(0))
                .collect(),
        }
    }

    /// The shared table for `range`.
    pub fn for_range(range: &HsvRange) -> std::sync::Arc<ColourTable> {
        use std::sync::{Arc, Mutex};
        static TABLES: Mutex<Vec<(HsvRange, Arc<ColourTable>)>> = Mutex::new(Vec::new());
        let mut tables = TABLES.lock().unwrap_or_else(|p| p.into_inner());
        if let Some((_, t)) = tables.iter().find(|(r, _)| r == range) {
            return t.clone();
        }
        let t = Arc::new(ColourTable::new(range));
        tables.push((*range, t.clone()));
        t
    }

    #[inline]
    pub fn contains(&self, r: u8, g: u8, b: u8) -> bool {
        let (w, bit) = word_and_bit(r, g, b);
        // Acquire pairs with `fill`'s release: a word seen filled is read
        // as it was filled (and its block exists).
        let word = match self.blocks[w / BLOCK_WORDS].get() {
            Some(block) if self.filled[w >> 6].load(Ordering::Acquire) >> (w & 63) & 1 != 0 => {
                block[w % BLOCK_WORDS].load(Ordering::Relaxed)
            }
            _ => self.fill(w),
        };
        word >> bit & 1 != 0
    }

    /// Computes word `w` (64 colours: one red, four greens, sixteen blues
    /// of its block), stores it and marks it filled. Two threads that fill
    /// the same word store the same bits.
    #[cold]
    fn fill(&self, w: usize) -> u64 {
        let (block, first) = (w / BLOCK_WORDS, (w % BLOCK_WORDS) << 6);
        let high = |shift: usize| ((block >> shift & 15) << 4) as u8;
        let (r0, g0, b0) = (high(8), high(4), high(0));
        let word = (0..64usize).fold(0u64, |word, k| {
            let j = first + k;
            let (r, g, b) = (r0 + (j >> 8) as u8, g0 + (j >> 4 & 15) as u8, b0 + (j & 15) as u8);
            word | (self.range.contains_rgb(r, g, b) as u64) << k
        });
        let bits = self.blocks[block].get_or_init(|| Box::new(std::array::from_fn(|_| AtomicU64::new(0))));
        bits[w % BLOCK_WORDS].store(word, Ordering::Relaxed);
        self.filled[w >> 6].fetch_or(1 << (w & 63), Ordering::Release);
        word
    }
}

/// The 0/255 mask of pixels whose HSV lies in `range`.
pub fn mask(img: &RgbImage, range: &HsvRange) -> GrayImage {
    let mut out = GrayImage::new(img.width(), img.height());
    for (dst, src) in out.as_mut().iter_mut().zip(img.as_raw().chunks_exact(3)) {
        *dst = if range.contains(rgb_to_hsv(src[0], src[1], src[2])) {
            255
        } else {
            0
        };
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn primaries_and_greys() {
        assert_eq!(rgb_to_hsv(255, 0, 0), [0, 255, 255]);
        assert_eq!(rgb_to_hsv(0, 255, 0), [60, 255, 255]);
        assert_eq!(rgb_to_hsv(0, 0, 255), [120, 255, 255]);
        assert_eq!(rgb_to_hsv(255, 255, 0), [30, 255, 255]);
        assert_eq!(rgb_to_hsv(128, 128, 128), [0, 0, 128]);
        assert_eq!(rgb_to_hsv(0, 0, 0), [0, 0, 0]);
        // Magenta wraps to the top of the hue circle.
        assert_eq!(rgb_to_hsv(255, 0, 255), [150, 255, 255]);
    }

    #[test]
    fn a_reversed_hue_interval_wraps() {
        let red = HsvRange {
            lower: [170, 100, 40],
            upper: [10, 255, 255],
        };
        assert!(red.contains([0, 200, 200]) && red.contains([179, 200, 200]) && red.contains([10, 200, 200]));
        assert!(
            !red.contains([11, 200, 200]) && !red.contains([169, 200, 200]) && !red.contains([0, 99, 200])
        );
    }

    #[test]
    fn the_table_agrees_with_the_conversion() {
        for range in [
            HsvRange {
                lower: [15, 120, 60],
                upper: [35, 255, 255],
            },
            HsvRange {
                lower: [170, 100, 40],
                upper: [14, 255, 255],
            },
        ] {
            table_agrees(&range);
        }
    }

    #[test]
    fn every_colour_has_its_own_bit() {
        let mut seen = vec![false; 1 << 24];
        for r in 0..=255u8 {
            for g in 0..=255u8 {
                for b in 0..=255u8 {
                    let (w, bit) = word_and_bit(r, g, b);
                    let i = w << 6 | bit as usize;
                    assert!(!seen[i], "{r} {g} {b}");
                    seen[i] = true;
                }
            }
        }
    }

    fn table_agrees(range: &HsvRange) {
        let t = ColourTable::for_range(range);
        for r in (0..=255u8).step_by(3) {
            for g in (0..=255u8).step_by(5) {
                for b in (0..=255u8).step_by(7) {
                    assert_eq!(
                        t.contains(r, g, b),
                        range.contains(rgb_to_hsv(r, g, b)),
                        "{r} {g} {b}"
                    );
                }
            }
        }
    }
}
