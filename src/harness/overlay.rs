//! A caption over a video frame: a few lines of white text in a dark,
//! half-transparent box at the frame's bottom left (a broadcast's lower
//! third, over the floor in front of the table, where the ball rarely
//! goes), drawn with plotters straight onto the frame's pixels.

use crate::error::{Error, Result};
use crate::harness::plot::register_font;
use image::RgbImage;
use plotters::prelude::*;

/// A box in pixels: left, top, width, height.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct PixelBox {
    pub x: u32,
    pub y: u32,
    pub width: u32,
    pub height: u32,
}

impl PixelBox {
    pub fn contains(&self, x: u32, y: u32) -> bool {
        (self.x..self.x + self.width).contains(&x) && (self.y..self.y + self.height).contains(&y)
    }
}

/// Text height for a frame `height` pixels high (20 px at 480).
fn font_px(height: u32) -> u32 {
    (height / 24).max(8)
}

/// The caption's padding and line spacing.
fn metrics(height: u32) -> (u32, u32) {
    let f = font_px(height);
    (f / 2, f * 13 / 10)
}

/// How much of a frame `height` pixels high a caption of `lines` lines
/// covers from the bottom edge up (its box and the gap below it).
pub fn reserved_height(lines: usize, height: u32) -> u32 {
    let (pad, line) = metrics(height);
    if lines == 0 {
        0
    } else {
        3 * pad + line * lines as u32
    }
}

fn caption_error(e: impl std::fmt::Display) -> Error {
    Error::Caption {
        reason: e.to_string(),
    }
}

/// Draws `lines` onto `frame`; returns the box it covers, or `None` when
/// there is nothing to draw or no font (see `register_font`).
pub fn draw_caption(frame: &mut RgbImage, lines: &[String]) -> Result<Option<PixelBox>> {
    if lines.is_empty() || !register_font() {
        return Ok(None);
    }
    let (w, h) = frame.dimensions();
    let (pad, line) = metrics(h);
    let style = ("sans-serif", font_px(h)).into_font().color(&WHITE);
    let area = BitMapBackend::with_buffer(frame, (w, h)).into_drawing_area();
    let mut text_width = 0;
    for l in lines {
        text_width = text_width.max(area.estimate_text_size(l, &style).map_err(caption_error)?.0);
    }
    let height = reserved_height(lines.len(), h) - pad;
    let b = PixelBox {
        x: pad,
        y: h.saturating_sub(height + pad),
        width: (text_width + 2 * pad).min(w.saturating_sub(2 * pad)),
        height: height.min(h),
    };
    let (x0, y0) = (b.x as i32, b.y as i32);
    let (x1, y1) = (x0 + b.width as i32 - 1, y0 + b.height as i32 - 1);
    area.draw(&Rectangle::new(
        [(x0, y0), (x1, y1)],
        RGBAColor(0, 0, 0, 0.6).filled(),
    ))
    .map_err(caption_error)?;
    for (i, l) in lines.iter().enumerate() {
        let at = (x0 + pad as i32, y0 + (pad + line * i as u32) as i32);
        area.draw(&Text::new(l.as_str(), at, style.clone()))
            .map_err(caption_error)?;
    }
    area.present().map_err(caption_error)?;
    Ok(Some(b))
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A frame with something in every pixel (a gradient).
    fn frame() -> RgbImage {
        RgbImage::from_fn(640, 480, |x, y| image::Rgb([(x / 3) as u8, (y / 2) as u8, 90]))
    }

    #[test]
    fn the_caption_changes_only_its_box_and_writes_white_text_in_it() {
        let before = frame();
        let mut after = before.clone();
        let lines = [
            "throw 3".to_owned(),
            "4 cups left".to_owned(),
            "throw 3 — in cup 4".to_owned(),
        ];
        let b = draw_caption(&mut after, &lines)
            .unwrap()
            .expect("DejaVu Sans: fonts-dejavu-core");
        assert!(b.x + b.width < 320 && b.y > 360 && b.y + b.height <= 480, "{b:?}");
        assert_eq!(480 - b.y, reserved_height(3, 480), "{b:?}");
        let (_, line) = metrics(480);
        let mut white = [0; 3];
        for (x, y, p) in after.enumerate_pixels() {
            if !b.contains(x, y) {
                assert_eq!(p, before.get_pixel(x, y), "({x}, {y}) outside {b:?}");
            } else if p.0.iter().all(|&c| c > 200) {
                let row = (y.saturating_sub(b.y) / line).min(2);
                white[row as usize] += 1;
            }
        }
        // Each line's strokes (20 px text), in its own band of the box.
        assert!(white.iter().all(|&n| n > 100), "white pixels by line: {white:?}");
        let (changed, inside) = (
            after
                .pixels()
                .zip(before.pixels())
                .filter(|(a, b)| a != b)
                .count(),
            (b.width * b.height) as usize,
        );
        assert!(
            changed > inside * 9 / 10,
            "the box darkens what it covers: {changed} of {inside}"
        );
    }

    #[test]
    fn no_lines_draw_nothing() {
        let mut f = frame();
        assert_eq!(draw_caption(&mut f, &[]).unwrap(), None);
        assert_eq!(f, frame());
        assert_eq!(reserved_height(0, 480), 0);
    }
}
