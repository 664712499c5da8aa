//! `metrics.json`: one typed record, [`Metrics`], for every algorithm and dimension
//! (`docs/metrics.md` documents every key), and [`measure`], the same record for particles
//! that came from elsewhere.
//!
//! * [`record`]: the keys every packing has;
//! * [`methods`]: the sections one method adds (advancing front, XProtoSphere);
//! * [`measure`](mod@measure): the shared part, computed from the particles alone.

pub mod measure;
pub mod methods;
pub mod record;

pub use measure::{measure, measure_with_contacts, Container, Measured, CONTACT_ANGLE_BINS_2D};
pub use methods::{AdvancingFrontMetrics, DistanceFieldMetrics, SdfMetrics, ShakeMetrics, TargetMetrics};
pub use record::{
    AdvancingFrontTimes, ComponentMetrics, ContactAngles, DomainMetrics, Metrics, RadiusSummary, TilesMetrics, Times,
    VoxelMetrics, XpsTimes,
};
