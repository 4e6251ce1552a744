//! Video of an episode: the broadcast camera (fixed, or tracking a point)
//! rendered at a fixed rate of simulated time, optionally captioned, piped
//! as raw RGB frames into `ffmpeg` (H.264 MP4), and/or written as numbered
//! PNGs.

use crate::brain::vision::camera::PinholeCamera;
use crate::error::{Error, Result};
use crate::harness::overlay::{self, PixelBox};
use crate::harness::tracking::Tracker;
use crate::mujoco::{CameraId, Renderer, View};
use crate::plant::Scene;
use image::RgbImage;
use nalgebra::Vector3;
use std::io::Write;
use std::path::{Path, PathBuf};
use std::process::{Child, ChildStdin, Command, Stdio};

/// An `ffmpeg` process encoding raw RGB frames from its stdin.
pub struct FfmpegWriter {
    child: Child,
    stdin: Option<ChildStdin>,
    path: PathBuf,
    frame_bytes: usize,
}

impl FfmpegWriter {
    pub fn create(path: &Path, width: u32, height: u32, fps: u32) -> Result<FfmpegWriter> {
        if !width.is_multiple_of(2) || !height.is_multiple_of(2) {
            return Err(Error::InvalidArgument {
                name: "video size",
                value: format!("{width}x{height}"),
                expected: "even width and height (H.264, yuv420p)",
            });
        }
        let child = Command::new("ffmpeg")
            .args(["-loglevel", "error", "-y", "-f", "rawvideo", "-pix_fmt", "rgb24"])
            .args([
                "-s",
                &format!("{width}x{height}"),
                "-r",
                &fps.to_string(),
                "-i",
                "-",
            ])
            .args([
                "-c:v", "libx264", "-preset", "veryfast", "-crf", "20", "-pix_fmt", "yuv420p",
            ])
            .arg(path)
            .stdin(Stdio::piped())
            .stdout(Stdio::null())
            .stderr(Stdio::piped())
            .spawn()
            .map_err(|e| Error::Output {
                path: path.to_path_buf(),
                reason: format!("cannot start ffmpeg ({e}): apt-get install ffmpeg"),
            })?;
        let mut child = child;
        let stdin = child.stdin.take();
        Ok(FfmpegWriter {
            child,
            stdin,
            path: path.to_path_buf(),
            frame_bytes: (width * height * 3) as usize,
        })
    }

    pub fn push(&mut self, rgb: &RgbImage) -> Result<()> {
        if rgb.as_raw().len() != self.frame_bytes {
            return Err(self.output_error("the frame size changed".into()));
        }
        let Some(stdin) = self.stdin.as_mut() else {
            return Err(self.output_error("the video is already finished".into()));
        };
        if let Err(e) = stdin.write_all(rgb.as_raw()) {
            // A closed pipe means ffmpeg gave up: its own message says why.
            let reason = self.wait_for_ffmpeg().err().unwrap_or_else(|| e.to_string());
            return Err(self.output_error(reason));
        }
        Ok(())
    }

    fn output_error(&self, reason: String) -> Error {
        Error::Output {
            path: self.path.clone(),
            reason,
        }
    }

    /// Closes ffmpeg's input and waits; `Err(reason)` if ffmpeg failed.
    fn wait_for_ffmpeg(&mut self) -> std::result::Result<(), String> {
        drop(self.stdin.take());
        let mut stderr = String::new();
        if let Some(mut e) = self.child.stderr.take() {
            use std::io::Read;
            let _ = e.read_to_string(&mut stderr);
        }
        match self.child.wait() {
            Ok(status) if status.success() => Ok(()),
            Ok(status) => Err(format!("ffmpeg failed ({status}): {}", stderr.trim())),
            Err(e) => Err(format!("cannot wait for ffmpeg: {e}")),
        }
    }

    /// Closes the stream and waits for ffmpeg; fails if it did.
    pub fn finish(mut self) -> Result<()> {
        self.wait_for_ffmpeg().map_err(|reason| self.output_error(reason))
    }
}

impl Drop for FfmpegWriter {
    fn drop(&mut self) {
        drop(self.stdin.take());
        let _ = self.child.wait();
    }
}

/// What a frame showed: the scene, the camera it was rendered from, the
/// frame as written and where its caption covers it.
pub struct Frame<'a> {
    pub scene: &'a Scene,
    pub camera: &'a PinholeCamera,
    pub image: &'a RgbImage,
    pub caption: Option<PixelBox>,
}

/// Called with every frame before it is written: how a test sees what each
/// frame shows.
pub type FrameHook = Box<dyn FnMut(&Frame)>;

/// Renders a camera every 1/fps s of simulated time into a video and/or
/// PNGs; optionally turning it to follow a point ([`Recorder::tracking`])
/// and with a caption over each frame ([`Recorder::set_caption`]). What to
/// follow and what to write is its owner's business: it knows no game.
pub struct Recorder {
    renderer: Renderer,
    camera: CameraId,
    width: u32,
    height: u32,
    period: f64,
    next: f64,
    frames: usize,
    video: Option<FfmpegWriter>,
    png_dir: Option<PathBuf>,
    tracker: Option<Tracker>,
    target: Option<Vector3<f64>>,
    caption: Vec<String>,
    hook: Option<FrameHook>,
}

impl Recorder {
    pub fn new(
        scene: &Scene,
        camera: CameraId,
        (width, height): (u32, u32),
        fps: u32,
        video: Option<&Path>,
        png_dir: Option<&Path>,
    ) -> Result<Recorder> {
        let renderer = Renderer::new(scene.sim.model())?;
        let video = video
            .map(|p| FfmpegWriter::create(p, width, height, fps))
            .transpose()?;
        if let Some(dir) = png_dir {
            std::fs::create_dir_all(dir).map_err(|source| Error::Io {
                path: dir.to_path_buf(),
                source,
            })?;
        }
        Ok(Recorder {
            renderer,
            camera,
            width,
            height,
            period: 1.0 / fps as f64,
            next: scene.sim.time(),
            frames: 0,
            video,
            png_dir: png_dir.map(Path::to_path_buf),
            tracker: None,
            target: None,
            caption: Vec::new(),
            hook: None,
        })
    }

    /// The camera turns to keep what [`Recorder::follow`] names in frame
    /// (see [`Tracker`]), from the recorder's camera.
    pub fn tracking(mut self, scene: &Scene) -> Result<Recorder> {
        let mut t = Tracker::new(&scene.sim, self.camera, self.width, self.height)?;
        t.reserve_bottom(self.reserved_fraction());
        self.tracker = Some(t);
        Ok(self)
    }

    /// The point a tracking camera keeps in frame from the next frame on
    /// (none: it eases back to its own framing).
    pub fn follow(&mut self, target: Option<Vector3<f64>>) {
        self.target = target;
    }

    /// Lines written over every later frame (none: no caption); a tracking
    /// camera keeps what it follows clear of them.
    pub fn set_caption(&mut self, lines: Vec<String>) {
        self.caption = lines;
        let reserve = self.reserved_fraction();
        if let Some(t) = &mut self.tracker {
            t.reserve_bottom(reserve);
        }
    }

    fn reserved_fraction(&self) -> f64 {
        overlay::reserved_height(self.caption.len(), self.height) as f64 / self.height as f64
    }

    /// Calls `hook` with every later frame (see [`FrameHook`]).
    pub fn on_frame(&mut self, hook: FrameHook) {
        self.hook = Some(hook);
    }

    /// The camera the next frame is rendered from (as the last frame left
    /// it, when tracking), as a pinhole model.
    pub fn camera(&self, scene: &Scene) -> PinholeCamera {
        match &self.tracker {
            Some(t) => t.camera(self.width, self.height),
            None => PinholeCamera::from_model(&scene.sim, self.camera, self.width, self.height),
        }
    }

    /// Captures a frame if one is due at the simulation's current time.
    pub fn capture(&mut self, scene: &Scene) -> Result<()> {
        if scene.sim.time() + 1e-9 < self.next {
            return Ok(());
        }
        self.next += self.period;
        let view = match &mut self.tracker {
            Some(t) => {
                t.step(self.target.as_ref(), self.period);
                t.view()
            }
            None => View::Fixed(self.camera),
        };
        let (mut rgb, _) = self
            .renderer
            .render_view(&scene.sim, view, self.width, self.height, false)?;
        let caption = overlay::draw_caption(&mut rgb, &self.caption)?;
        let camera = self.camera(scene);
        if let Some(hook) = &mut self.hook {
            hook(&Frame {
                scene,
                camera: &camera,
                image: &rgb,
                caption,
            });
        }
        self.write(&rgb)
    }

    fn write(&mut self, rgb: &RgbImage) -> Result<()> {
        if let Some(v) = &mut self.video {
            v.push(rgb)?;
        }
        if let Some(dir) = &self.png_dir {
            let path = dir.join(format!("frame_{:05}.png", self.frames));
            rgb.save(&path).map_err(|e| Error::Output {
                path: path.clone(),
                reason: e.to_string(),
            })?;
        }
        self.frames += 1;
        Ok(())
    }

    pub fn frames(&self) -> usize {
        self.frames
    }

    /// Finishes the video file.
    pub fn finish(self) -> Result<usize> {
        if let Some(v) = self.video {
            v.finish()?;
        }
        Ok(self.frames)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn ffmpeg_failing_names_the_file_and_its_reason_not_a_broken_pipe() {
        let path = Path::new("/no/such/dir/x.mp4");
        let mut writer = FfmpegWriter::create(path, 64, 48, 30).unwrap();
        let frame = image::RgbImage::new(64, 48);
        let pushed = (0..1000).find_map(|_| writer.push(&frame).err());
        let err = pushed.unwrap_or_else(|| writer.finish().unwrap_err());
        let Error::Output { path: p, reason } = &err else {
            panic!("{err:?}")
        };
        assert_eq!(p, path);
        assert!(reason.starts_with("ffmpeg failed"), "{reason}");
        assert!(reason.contains("No such file or directory"), "{reason}");
        assert!(!reason.contains("Broken pipe"), "{reason}");
    }
}
