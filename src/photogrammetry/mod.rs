//! Camera resection, projection and rectification with the collinearity equations
//! (BRIEF section 8, eq. 29-30), and the synthetic field campaign of BRIEF sections 7-8.
//!
//! - [`camera`]: interior orientation (pixels, focal length, principal point, distortion) and
//!   `CAMERA.toml`;
//! - [`collinearity`]: BRIEF eq. 29-30 and their Jacobians;
//! - [`pnp`]: DLT and EPnP closed-form poses (starting points, and the standard PnP the
//!   resection is compared with);
//! - [`resect`](mod@resect): least-squares resection with covariance, conditioning and warnings;
//! - [`rectify`](mod@rectify): image rays onto a horizontal plane or the vertical surface through
//!   an orthogonal, with propagated uncertainty;
//! - [`pose_file`]: the pose JSON written by `surfbreak resect` and read by `project`/`rectify`;
//! - [`field_campaign`]: the synthetic Whangamata photo campaign and the field barrel table.

pub mod camera;
pub mod collinearity;
mod error;
pub mod field_campaign;
pub mod lm;
pub mod pnp;
pub mod pose_file;
pub mod rectify;
pub mod resect;

pub use camera::{Camera, PoseGuess, read_camera};
pub use collinearity::Pose;
pub use error::PhotogrammetryError;
pub use rectify::{Rectified, Surface, rectify_point};
pub use resect::{ControlPoint, ResectParams, Resection, RobustLoss, resect};
