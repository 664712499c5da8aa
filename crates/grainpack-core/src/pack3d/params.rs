//! Parameters of the 3D advancing front.

use crate::error::CoreError;
use serde::Serialize;

/// Rejections a front may suffer (with room left for the smallest radius) before it is
/// removed: the thesis's `maxRejections` (section 6.3).
pub const DEFAULT_MAX_REJECTIONS: u32 = 6;
/// Size of the newly-rejected radius queue that forces a flush into the previous one
/// (the thesis's `maxQueueSize`).
pub const DEFAULT_MAX_QUEUE_SIZE: usize = 10;

/// How valid candidate centres are ranked.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "lowercase")]
pub enum Ranking3 {
    /// Closest to the seed point (the thesis's DF, AF16): concentric growth.
    Df,
    /// Most spheres touched (gap below the contact tolerance), then closest to the seed.
    Contacts,
}

impl Ranking3 {
    /// Names as written in scenarios.
    pub const NAMES: [&'static str; 2] = ["df", "contacts"];
    /// Parse a name.
    pub fn from_name(s: &str) -> Option<Ranking3> {
        Some(match s {
            "df" => Ranking3::Df,
            "contacts" => Ranking3::Contacts,
            _ => return None,
        })
    }
}

/// Everything the 3D advancing front needs besides the container and the distribution.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Af3dParams {
    /// Candidate ranking.
    pub ranking: Ranking3,
    /// Rejections a front with room for the smallest radius may suffer before removal.
    pub max_rejections: u32,
    /// Size of the newly-rejected queue that forces a flush (at least 1).
    pub max_queue_size: usize,
    /// Also place spheres tangent to two spheres and the wall (a denser layer along it).
    pub wall_candidates: bool,
    /// After the front dies, seed it again wherever a sphere of the smallest radius still
    /// fits (pockets it could not reach, parts of the container it never entered).
    pub reseed: bool,
    /// Where the front starts; `None`: see [`Af3dParams::seed_at_wall`].
    pub seed_position: Option<[f64; 3]>,
    /// Without a `seed_position`, start at the wall (the first point a largest sphere fits
    /// at on the way from the low corner of the container's box to its centre), so that
    /// the front meets the wall across rather than head-on and builds the wall layer as it
    /// slides along; false: at the centre of the box. Either falls back to the roomiest of
    /// random points.
    pub seed_at_wall: bool,
    /// Run half of each candidate scan on a second thread (how the packing is computed,
    /// not what it is: the same bits either way). For a front that runs alone on a machine
    /// with a core to spare; fronts already run side by side (components, tiles) leave it
    /// off.
    #[serde(skip)]
    pub scan_helper: bool,
}

impl Default for Af3dParams {
    fn default() -> Self {
        Af3dParams {
            ranking: Ranking3::Df,
            max_rejections: DEFAULT_MAX_REJECTIONS,
            max_queue_size: DEFAULT_MAX_QUEUE_SIZE,
            wall_candidates: true,
            reseed: true,
            seed_position: None,
            seed_at_wall: true,
            scan_helper: false,
        }
    }
}

impl Af3dParams {
    /// Check the ranges; keys are named as in a scenario's `[method]` table.
    pub fn validate(&self) -> Result<(), CoreError> {
        if self.max_queue_size == 0 {
            return Err(CoreError::param("method.max_queue_size", "must be at least 1"));
        }
        if let Some(s) = self.seed_position {
            if !s.iter().all(|x| x.is_finite()) {
                return Err(CoreError::param("domain.seed_position", "must be three finite numbers"));
            }
        }
        Ok(())
    }
}
