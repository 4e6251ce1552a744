//! Typed indices of model elements, obtained by name through [`Model`](super::Model).
//!
//! An id is only meaningful for the model it was looked up in (or a copy of
//! it); using it with another model indexes that model's arrays and panics if
//! out of range, never reads out of bounds.

use super::sys;

/// An element kind that can be looked up by name.
pub trait ElementId: Copy + Sized {
    /// MuJoCo's object type for `mj_name2id`.
    const OBJ: sys::mjtObj;
    /// Human-readable kind, used in error messages.
    const KIND: &'static str;
    /// Wraps a raw index.
    fn from_index(index: usize) -> Self;
    /// The raw index into the model's arrays.
    fn index(self) -> usize;
}

macro_rules! element_id {
    ($(#[$doc:meta])* $name:ident, $obj:path, $kind:literal) => {
        $(#[$doc])*
        #[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord)]
        pub struct $name(usize);

        impl ElementId for $name {
            const OBJ: sys::mjtObj = $obj;
            const KIND: &'static str = $kind;
            fn from_index(index: usize) -> Self {
                $name(index)
            }
            fn index(self) -> usize {
                self.0
            }
        }

        impl $name {
            /// The raw index into the model's arrays.
            pub fn index(self) -> usize {
                self.0
            }
        }
    };
}

element_id!(
    /// A body.
    BodyId, sys::mjtObj__mjOBJ_BODY, "body"
);
element_id!(
    /// A joint.
    JointId, sys::mjtObj__mjOBJ_JOINT, "joint"
);
element_id!(
    /// A geom.
    GeomId, sys::mjtObj__mjOBJ_GEOM, "geom"
);
element_id!(
    /// A site.
    SiteId, sys::mjtObj__mjOBJ_SITE, "site"
);
element_id!(
    /// A camera.
    CameraId, sys::mjtObj__mjOBJ_CAMERA, "camera"
);
element_id!(
    /// An actuator.
    ActuatorId, sys::mjtObj__mjOBJ_ACTUATOR, "actuator"
);
element_id!(
    /// An equality constraint.
    EqualityId, sys::mjtObj__mjOBJ_EQUALITY, "equality"
);
