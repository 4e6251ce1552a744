//! Perception: finding the balls and the cups in the overhead camera's image.
//!
//! [`hsv`] converts colours as OpenCV does, [`blobs`] labels connected
//! components, [`detector`] filters blobs and locates balls, [`cups`] finds
//! the cups' rims, [`camera`] is the pinhole model that turns pixels into
//! table coordinates.

pub mod blobs;
pub mod camera;
pub mod cups;
pub mod detector;
pub mod hsv;

pub use camera::PinholeCamera;
pub use cups::{CupConfig, CupSpec, DetectedCup, detect_cups};
pub use detector::{
    Detection, Detections, DetectorConfig, Rejection, annotate, ball_coloured_blobs, detect_balls,
};
