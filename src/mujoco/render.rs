//! Offscreen rendering of a [`Simulation`] through MuJoCo's renderer.

use super::gl::GlContext;
use super::ids::CameraId;
use super::model::Model;
use super::simulation::Simulation;
use super::{check, sys};
use crate::error::{Error, Result};
use image::{ImageBuffer, Luma, RgbImage};

/// Depth image in metres along the camera axis.
pub type DepthImage = ImageBuffer<Luma<f32>, Vec<f32>>;

/// Where an image is rendered from.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum View {
    /// A camera of the model.
    Fixed(CameraId),
    /// MuJoCo's free camera, with the model's `<visual><global fovy>`: its
    /// optical centre `distance` back from `lookat` along the view
    /// direction, which points `azimuth` degrees about +z from +x and
    /// `elevation` degrees above the horizontal; image up is the vertical
    /// tilted by the elevation (no roll).
    Free {
        lookat: [f64; 3],
        distance: f64,
        azimuth: f64,
        elevation: f64,
    },
}

/// A window of an image, as a camera's region of interest: columns
/// `x..x + width` and rows `y..y + height`, row 0 at the top. Rendering
/// only the window costs a fraction of the full frame's pixels, and the
/// window may lie in an image larger than the offscreen buffer.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Window {
    pub x: u32,
    pub y: u32,
    pub width: u32,
    pub height: u32,
}

impl Window {
    /// The whole of a `width` x `height` image.
    pub fn full(width: u32, height: u32) -> Window {
        Window {
            x: 0,
            y: 0,
            width,
            height,
        }
    }

    /// The window of half-size `half` (px) around `centre`, its corner on
    /// a multiple of `align`, cut to a `width` x `height` image; `None`
    /// where nothing of it is in the image.
    pub fn around(centre: [f64; 2], half: f64, (width, height): (u32, u32), align: u32) -> Option<Window> {
        let align = align.max(1);
        let span = |c: f64, size: u32| {
            let lo = ((c - half).floor().max(0.0) as u32) / align * align;
            let hi = ((c + half).ceil().min(size as f64)).max(0.0) as u32;
            (hi > lo && c.is_finite()).then_some((lo, hi - lo))
        };
        let (x, w) = span(centre[0], width)?;
        let (y, h) = span(centre[1], height)?;
        Some(Window {
            x,
            y,
            width: w,
            height: h,
        })
    }

    /// Whether it lies in a `width` x `height` image and is not empty.
    fn fits(&self, width: u32, height: u32) -> bool {
        self.width > 0
            && self.height > 0
            && self.x.checked_add(self.width).is_some_and(|r| r <= width)
            && self.y.checked_add(self.height).is_some_and(|b| b <= height)
    }
}

/// Largest image side rendered (tiled), as GL's usual texture limit: a
/// bound on what a typo in a size can allocate.
pub const MAX_IMAGE_SIDE: u32 = 16384;

/// Samples along each side of a pixel: a frame is drawn at this multiple
/// of its size and each pixel is the mean of its square of samples, as a
/// sensor's pixel integrates the light over its area. Four samples a
/// pixel, as the 4x multisampling it replaces (session 32), each of them
/// shaded, and without the multisampling that llvmpipe pays for per
/// triangle and per sample: a calibration window and the 640 x 480 look
/// cost half as much (README, "Wall time and memory").
pub const SUPERSAMPLING: u32 = 2;

/// Owns MuJoCo's visual scene, options and rendering context (and the GL
/// context they live in). Dropping it frees them in order, with the GL
/// context current.
///
/// Not `Send`: an OpenGL context is bound to the thread that made it
/// current, and MuJoCo's `mjrContext` holds that context's objects. Create
/// one renderer per thread that renders.
pub struct Renderer {
    scene: Box<sys::mjvScene>,
    option: Box<sys::mjvOption>,
    context: Box<sys::mjrContext>,
    gl: GlContext,
    /// The largest window drawn at once, in image pixels: the offscreen
    /// framebuffer (from the model's `<visual><global>`) over
    /// [`SUPERSAMPLING`].
    max_size: (u32, u32),
    /// Fingerprint of the model the context was made for.
    layout: (usize, usize, usize),
    depth_range: (f64, f64),
    /// Whether each frame's scene is pruned for its view (see
    /// [`Renderer::set_pruning`]).
    pruning: bool,
}

impl Renderer {
    /// Makes a GL context (see [`GlContext::new`]) and MuJoCo's rendering
    /// context for `model`.
    pub fn new(model: &Model) -> Result<Renderer> {
        Renderer::with_context(model, GlContext::new()?)
    }

    /// As [`Renderer::new`], with a given GL context.
    pub fn with_context(model: &Model, mut gl: GlContext) -> Result<Renderer> {
        gl.make_current()?;
        let mut scene: Box<sys::mjvScene> = Box::default();
        let mut option: Box<sys::mjvOption> = Box::default();
        let mut context: Box<sys::mjrContext> = Box::default();
        // SAFETY: the structs are valid for writing; the default initialisers
        // fill them before any other use.
        unsafe {
            sys::mjv_defaultScene(scene.as_mut());
            sys::mjv_defaultOption(option.as_mut());
            sys::mjr_defaultContext(context.as_mut());
        }
        // SAFETY: valid model and scene; the scene owns what it allocates
        // until mjv_freeScene in Drop.
        check("mjv_makeScene", unsafe {
            sys::bp_make_scene(model.as_ptr(), scene.as_mut(), 4000)
        })?;
        // SAFETY: a GL context is current on this thread (made current above).
        let code = unsafe {
            sys::bp_make_context(
                model.as_ptr(),
                context.as_mut(),
                sys::mjtFontScale__mjFONTSCALE_100 as i32,
            )
        };
        if let Err(e) = check("mjr_makeContext", code) {
            // SAFETY: free what was made; freeing a default context is a no-op.
            unsafe {
                sys::mjr_freeContext(context.as_mut());
                sys::mjv_freeScene(scene.as_mut());
            }
            return Err(e);
        }
        let k = SUPERSAMPLING;
        let max_size = (
            context.offWidth.max(0) as u32 / k,
            context.offHeight.max(0) as u32 / k,
        );
        if max_size.0 == 0 || max_size.1 == 0 {
            return Err(Error::Mujoco {
                call: "mjr_makeContext",
                message: "made no offscreen framebuffer".into(),
            });
        }
        Ok(Renderer {
            scene,
            option,
            context,
            gl,
            max_size,
            layout: (model.ngeom(), model.ncam(), model.nbody()),
            depth_range: model.depth_range(),
            pruning: true,
        })
    }

    /// Whether each frame's scene is pruned for its view before it is drawn
    /// (on by default): the model's geoms that lie wholly outside the view
    /// are left out, and the opaque, matte planes (the floor) drawn after
    /// the other opaque geoms, so that where the table hides them they
    /// fail the depth test instead of being shaded. The pixels and depths are the
    /// same either way; a small window draws far fewer geoms (llvmpipe
    /// spends a window's time on its draw calls, not its pixels). Off only
    /// to compare with MuJoCo's own drawing.
    pub fn set_pruning(&mut self, on: bool) {
        self.pruning = on;
    }

    /// What drives the GL context.
    pub fn gl_description(&self) -> &str {
        &self.gl.description
    }

    /// The largest window drawn at once (the offscreen buffer over
    /// [`SUPERSAMPLING`]): larger images are rendered in tiles.
    pub fn max_size(&self) -> (u32, u32) {
        self.max_size
    }

    /// Renders `sim` from a fixed camera: an RGB image with row 0 at the top,
    /// and optionally the depth in metres.
    pub fn render(
        &mut self,
        sim: &Simulation,
        camera: CameraId,
        width: u32,
        height: u32,
        with_depth: bool,
    ) -> Result<(RgbImage, Option<DepthImage>)> {
        self.render_view(sim, View::Fixed(camera), width, height, with_depth)
    }

    /// As [`Renderer::render`], from any [`View`].
    pub fn render_view(
        &mut self,
        sim: &Simulation,
        view: View,
        width: u32,
        height: u32,
        with_depth: bool,
    ) -> Result<(RgbImage, Option<DepthImage>)> {
        self.render_window(
            sim,
            view,
            (width, height),
            Window::full(width, height),
            with_depth,
        )
    }

    /// The `window` of the `full`-size image from `view`: the pixels the
    /// full image has there. A window larger than the offscreen buffer is
    /// rendered tile by tile.
    pub fn render_window(
        &mut self,
        sim: &Simulation,
        view: View,
        full: (u32, u32),
        window: Window,
        with_depth: bool,
    ) -> Result<(RgbImage, Option<DepthImage>)> {
        let (mw, mh) = self.max_size;
        if window.width <= mw && window.height <= mh {
            return self.render_tile(sim, view, full, window, with_depth);
        }
        let (width, height) = (window.width, window.height);
        if width > MAX_IMAGE_SIDE || height > MAX_IMAGE_SIDE {
            return Err(Error::ImageSize {
                width,
                height,
                max_width: MAX_IMAGE_SIDE,
                max_height: MAX_IMAGE_SIDE,
            });
        }
        let mut rgb = RgbImage::new(width, height);
        let mut depth = with_depth.then(|| DepthImage::new(width, height));
        for y in (0..height).step_by(mh as usize) {
            for x in (0..width).step_by(mw as usize) {
                let tile = Window {
                    x: window.x + x,
                    y: window.y + y,
                    width: mw.min(width - x),
                    height: mh.min(height - y),
                };
                let (t_rgb, t_depth) = self.render_tile(sim, view, full, tile, with_depth)?;
                image::imageops::replace(&mut rgb, &t_rgb, x.into(), y.into());
                if let (Some(d), Some(t)) = (depth.as_mut(), t_depth) {
                    image::imageops::replace(d, &t, x.into(), y.into());
                }
            }
        }
        Ok((rgb, depth))
    }

    /// A window that fits the offscreen buffer.
    fn render_tile(
        &mut self,
        sim: &Simulation,
        view: View,
        full: (u32, u32),
        window: Window,
        with_depth: bool,
    ) -> Result<(RgbImage, Option<DepthImage>)> {
        let m = sim.model();
        if (m.ngeom(), m.ncam(), m.nbody()) != self.layout {
            return Err(Error::LayoutMismatch {
                what: "rendering with a renderer made for another model",
            });
        }
        let mut cam = mjv_camera(m, view)?;
        let (mw, mh) = self.max_size;
        let (width, height) = (window.width, window.height);
        if width == 0 || height == 0 || width > mw || height > mh {
            return Err(Error::ImageSize {
                width,
                height,
                max_width: mw,
                max_height: mh,
            });
        }
        let most = i32::MAX as u32 / SUPERSAMPLING;
        if !window.fits(full.0, full.1) || full.0 > most || full.1 > most {
            return Err(Error::ImageWindow {
                window: [window.x, window.y, width, height],
                full: [full.0, full.1],
            });
        }
        self.gl.make_current()?;
        let k = SUPERSAMPLING;
        let (w, h) = ((width * k) as usize, (height * k) as usize);
        let mut rgb = vec![0u8; w * h * 3];
        let mut depth = if with_depth { vec![0f32; w * h] } else { Vec::new() };
        let depth_ptr = if with_depth {
            depth.as_mut_ptr()
        } else {
            std::ptr::null_mut()
        };
        // SAFETY: model, data, options, camera, scene and context are valid
        // and made for this model (layout checked above); the GL context is
        // current; the window, scaled by SUPERSAMPLING, fits the offscreen
        // buffer and the scaled full image (checked above, and max_size is
        // the buffer over SUPERSAMPLING); the pixel buffers hold w*h*3 bytes
        // and w*h floats. mjv_updateScene takes mjData* but only reads it.
        let code = unsafe {
            sys::bp_render_offscreen(
                m.as_ptr(),
                sim.data_ptr().cast_mut(),
                self.option.as_ref(),
                &mut cam,
                self.scene.as_mut(),
                self.context.as_mut(),
                (full.0 * k) as i32,
                (full.1 * k) as i32,
                (window.x * k) as i32,
                (window.y * k) as i32,
                w as i32,
                h as i32,
                i32::from(self.pruning),
                rgb.as_mut_ptr(),
                depth_ptr,
            )
        };
        check("mjr_render", code)?;
        let image = RgbImage::from_raw(width, height, pixel_means(&rgb, w, k as usize)).ok_or_else(|| {
            Error::Mujoco {
                call: "mjr_readPixels",
                message: "pixel buffer size mismatch".into(),
            }
        })?;
        let depth_image = if with_depth {
            let (near, far) = self.depth_range;
            let out = pixel_samples(&depth, w, k as usize)
                // Invert the perspective depth mapping of [near, far] to metres.
                .map(|z| (near / (1.0 - z as f64 * (1.0 - near / far))) as f32)
                .collect();
            DepthImage::from_raw(width, height, out)
        } else {
            None
        };
        Ok((image, depth_image))
    }
}

/// The image of an RGB frame drawn `k` times its size (`w` samples a row,
/// OpenGL's rows bottom-up): each pixel the rounded mean of its `k` x `k`
/// samples, rows top-down.
fn pixel_means(rgb: &[u8], w: usize, k: usize) -> Vec<u8> {
    let (cols, rows) = (w / k, rgb.len() / (3 * w * k));
    let mut out = vec![0u8; cols * rows * 3];
    let mut sums = vec![0u32; cols * 3];
    let (n, half) = ((k * k) as u32, (k * k / 2) as u32);
    for (dst, band) in out
        .chunks_exact_mut(cols * 3)
        .zip(rgb.chunks_exact(3 * w * k).rev())
    {
        sums.fill(0);
        for row in band.chunks_exact(3 * w) {
            for (s, px) in sums.chunks_exact_mut(3).zip(row.chunks_exact(3 * k)) {
                for sample in px.chunks_exact(3) {
                    s[0] += u32::from(sample[0]);
                    s[1] += u32::from(sample[1]);
                    s[2] += u32::from(sample[2]);
                }
            }
        }
        for (d, s) in dst.iter_mut().zip(&sums) {
            *d = ((s + half) / n) as u8;
        }
    }
    out
}

/// The depth of each pixel of a depth frame drawn `k` times its size: its
/// first sample (a depth is not averaged across an edge), rows top-down.
fn pixel_samples(depth: &[f32], w: usize, k: usize) -> impl Iterator<Item = f32> + '_ {
    depth
        .chunks_exact(w * k)
        .rev()
        .flat_map(move |band| band[(k - 1) * w..].iter().step_by(k).copied())
}

/// MuJoCo's camera for a view (checked: a camera of `m`, a finite free view
/// with a positive distance).
fn mjv_camera(m: &Model, view: View) -> Result<sys::mjvCamera> {
    let mut cam = sys::mjvCamera::default();
    // SAFETY: `cam` is valid for writing.
    unsafe { sys::mjv_defaultCamera(&mut cam) };
    match view {
        View::Fixed(camera) => {
            let camera = m.check_id(camera)?;
            cam.type_ = sys::mjtCamera__mjCAMERA_FIXED as i32;
            cam.fixedcamid = camera.index() as i32;
        }
        View::Free {
            lookat,
            distance,
            azimuth,
            elevation,
        } => {
            let finite = lookat
                .iter()
                .chain(&[distance, azimuth, elevation])
                .all(|v| v.is_finite());
            if !finite || distance <= 0.0 {
                return Err(Error::InvalidArgument {
                    name: "free view",
                    value: format!("{view:?}"),
                    expected: "finite, with a positive distance",
                });
            }
            cam.type_ = sys::mjtCamera__mjCAMERA_FREE as i32;
            (cam.lookat, cam.distance, cam.azimuth, cam.elevation) = (lookat, distance, azimuth, elevation);
        }
    }
    Ok(cam)
}

impl Drop for Renderer {
    fn drop(&mut self) {
        // The GL objects must be freed with their context current.
        let _ = self.gl.make_current();
        // SAFETY: both were made in `with_context` and are freed once; the GL
        // context (dropped after this, as a later field) is current.
        unsafe {
            sys::mjr_freeContext(self.context.as_mut());
            sys::mjv_freeScene(self.scene.as_mut());
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A 4 x 2 frame of samples (bottom-up rows, one value a pixel's
    /// channels) for a 2 x 1 image.
    fn frame(rows: [[u8; 4]; 2]) -> Vec<u8> {
        rows.iter().flatten().flat_map(|&v| [v, v, 255 - v]).collect()
    }

    #[test]
    fn a_pixel_is_the_rounded_mean_of_its_samples() {
        let means = pixel_means(&frame([[0, 1, 10, 20], [1, 1, 30, 41]]), 4, 2);
        // (0+1+1+1)/4 = 0.75 -> 1; (10+20+30+41)/4 = 25.25 -> 25; and the
        // third channel 255 - v: 254.25 -> 254, 229.75 -> 230.
        assert_eq!(means, vec![1, 1, 254, 25, 25, 230]);
    }

    #[test]
    fn rows_come_out_top_down_and_a_depth_takes_its_first_sample() {
        // Two bands of 2 x 2 samples, bottom-up: the image's bottom pixel
        // comes from the first band.
        let rgb: Vec<u8> = [[10u8; 2], [10; 2], [200; 2], [200; 2]]
            .iter()
            .flatten()
            .flat_map(|&v| [v; 3])
            .collect();
        assert_eq!(pixel_means(&rgb, 2, 2), vec![200, 200, 200, 10, 10, 10]);
        // Rows bottom-up: the top-left sample of each pixel is the last row
        // of its band, its first column.
        let depth = [1.0, 2.0, 3.0, 4.0, 5.0, 6.0, 7.0, 8.0];
        assert_eq!(pixel_samples(&depth, 2, 2).collect::<Vec<_>>(), vec![7.0, 3.0]);
        let one = pixel_samples(&depth, 2, 1).collect::<Vec<_>>();
        assert_eq!(one, vec![7.0, 8.0, 5.0, 6.0, 3.0, 4.0, 1.0, 2.0]);
    }
}
