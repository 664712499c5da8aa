//! `[method]` of the 3D advancing front (`algorithm = "advancing-front"`, `dimension = 3`):
//! straight into core's [`Af3dParams`], validated once by the core's own check.

use super::error::Problems;
use super::method::MethodContext;
use super::reader::{unknown_name, Section};
use grainpack_core::compact::CompactParams;
use grainpack_core::pack3d::{Af3dParams, Ranking3};
use serde::Serialize;

/// The keys of the 3D front's `[method]` table (besides `algorithm` and
/// `contact_tolerance`).
pub const AF3D_KEYS: [&str; 8] =
    ["ranking", "max_rejections", "max_queue_size", "wall_candidates", "reseed", "seed_at_wall", "compact", "relax"];

/// The 3D advancing front's settings.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Af3dSpec {
    /// The packer's parameters.
    #[serde(skip)]
    pub params: Af3dParams,
    /// The metric contact threshold, relative to `r_i + r_j`.
    pub contact_tolerance: f64,
    /// `compact = true`: the front packs shrunken radii, then growth and relaxation go
    /// towards jamming with these settings (the `[method.relax]` table applies to them).
    #[serde(skip)]
    pub compact: Option<CompactParams>,
}

impl Default for Af3dSpec {
    fn default() -> Self {
        Af3dSpec {
            params: Af3dParams::default(),
            contact_tolerance: grainpack_core::tolerance::METRIC_CONTACT_REL,
            compact: None,
        }
    }
}

/// Reads the 3D front's keys of `s`; `None` when any of them is wrong (each problem pushed).
pub(crate) fn parse_af3d(s: &mut Section<'_>, cx: &MethodContext<'_>, p: &mut Problems) -> Option<Af3dSpec> {
    let before = p.len();
    let mut spec = Af3dSpec::default();
    let af = &mut spec.params;
    if let Some(name) = s.str(p, "ranking") {
        match Ranking3::from_name(name) {
            Some(r) => af.ranking = r,
            None => p.push(s.key("ranking"), unknown_name("3D advancing-front ranking", name, &Ranking3::NAMES)),
        }
    }
    if let Some(n) = s.int(p, "max_rejections", 0, u32::MAX as i64) {
        af.max_rejections = n as u32;
    }
    if let Some(n) = s.int(p, "max_queue_size", 1, u32::MAX as i64) {
        af.max_queue_size = n as usize;
    }
    for (key, field) in [
        ("wall_candidates", &mut af.wall_candidates),
        ("reseed", &mut af.reseed),
        ("seed_at_wall", &mut af.seed_at_wall),
    ] {
        if let Some(b) = s.bool(p, key) {
            *field = b;
        }
    }
    let compact = s.bool(p, "compact") == Some(true);
    let mut cp = CompactParams::default();
    let relax_key = s.key("relax");
    if let Some(mut r) = s.table(p, "relax") {
        if !compact {
            p.push(relax_key, "applies to compaction only: set compact = true or remove [method.relax]");
        }
        let mut reach = 0.0;
        super::method::parse_relax(&mut r, p, &mut cp.relax, &mut reach);
        r.finish(p);
    }
    if compact {
        for e in cp.problems("method") {
            match e {
                grainpack_core::CoreError::InvalidParameter { key, message } => p.push(key, message),
                other => p.push(s.key("compact"), other.to_string()),
            }
        }
        spec.compact = Some(cp);
    }
    if let Some(x) = super::method::fraction(s, p, "contact_tolerance", false) {
        spec.contact_tolerance = x;
    }
    if let Some(sp) = cx.seed_position {
        if sp.len() == 3 {
            spec.params.seed_position = Some([sp[0], sp[1], sp[2]]);
        }
    }
    match spec.params.validate() {
        Err(grainpack_core::CoreError::InvalidParameter { key, message }) => p.push(key, message),
        Err(e) => p.push(s.key("algorithm"), e.to_string()),
        Ok(()) => {}
    }
    (p.len() == before).then_some(spec)
}
