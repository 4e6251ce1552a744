//! RGB → HSV in OpenCV's 8-bit convention (H in 0..180, S and V in 0..=255,
//! integer arithmetic with 12-bit fixed-point divisions), so that masks can
//! be compared pixel for pixel with `cv2.cvtColor(..., COLOR_RGB2HSV)` and
//! `cv2.inRange`.

use image::{GrayImage, RgbImage};

const SHIFT: u32 = 12;
const HALF: i32 = 1 << (SHIFT - 1);

/// Fixed-point reciprocal tables, as OpenCV builds them.
struct Tables {
    sdiv: [i32; 256],
    hdiv: [i32; 256],
}

fn tables() -> &'static Tables {
    static T: std::sync::OnceLock<Tables> = std::sync::OnceLock::new();
    T.get_or_init(|| {
        let mut sdiv = [0; 256];
        let mut hdiv = [0; 256];
        for i in 1..256 {
            sdiv[i] = ((255u32 << SHIFT) as f64 / i as f64).round() as i32;
            hdiv[i] = ((180u32 << SHIFT) as f64 / (6.0 * i as f64)).round() as i32;
        }
        Tables { sdiv, hdiv }
    })
}

/// One pixel's (H, S, V).
#[inline]
pub fn rgb_to_hsv(r: u8, g: u8, b: u8) -> [u8; 3] {
    let t = tables();
    let (r, g, b) = (r as i32, g as i32, b as i32);
    let v = r.max(g).max(b);
    let diff = v - r.min(g).min(b);
    let s = (diff * t.sdiv[v as usize] + HALF) >> SHIFT;
    let h = if v == r {
        g - b
    } else if v == g {
        b - r + 2 * diff
    } else {
        r - g + 4 * diff
    };
    let mut h = (h * t.hdiv[diff as usize] + HALF) >> SHIFT;
    if h < 0 {
        h += 180;
    }
    [h as u8, s as u8, v as u8]
}

/// An inclusive HSV box, as `cv2.inRange(hsv, lower, upper)`.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct HsvRange {
    pub lower: [u8; 3],
    pub upper: [u8; 3],
}

impl HsvRange {
    #[inline]
    pub fn contains(&self, hsv: [u8; 3]) -> bool {
        (0..3).all(|i| self.lower[i] <= hsv[i] && hsv[i] <= self.upper[i])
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
}
