//! Parameters of the 2D advancing-front packers (seed thesis, chapters 4 and 5).

use serde::Serialize;

/// The named variants of the seed thesis (section 6.2).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
pub enum Variant {
    /// Lozano et al. 2016: distance-to-first ranking only.
    AF16,
    /// Polygonal mesh ranking (IN, NP, PS, DF) and the rejection logic.
    AFMesh,
    /// AFMesh + internal strategy (hole filling).
    AFMeshIS,
    /// AFMesh + outer loop strategy (relocation with rollback).
    AFMeshOLS,
    /// AFMeshOLS + IS.
    AFMeshOLSIS,
    /// AFMeshOLSIS + boundary strategy.
    AFMeshOLSISBS,
}

impl Variant {
    /// All names, for messages.
    pub const NAMES: [&'static str; 6] = ["AF16", "AFMesh", "AFMeshIS", "AFMeshOLS", "AFMeshOLSIS", "AFMeshOLSISBS"];

    /// Parse a variant name (exact spelling, as in the thesis).
    pub fn from_name(s: &str) -> Option<Variant> {
        Some(match s {
            "AF16" => Variant::AF16,
            "AFMesh" => Variant::AFMesh,
            "AFMeshIS" => Variant::AFMeshIS,
            "AFMeshOLS" => Variant::AFMeshOLS,
            "AFMeshOLSIS" => Variant::AFMeshOLSIS,
            "AFMeshOLSISBS" => Variant::AFMeshOLSISBS,
            _ => return None,
        })
    }

    /// The name as written in scenarios.
    pub fn name(self) -> &'static str {
        Self::NAMES[self as usize]
    }

    /// Whether the ranking uses the polygonal mesh metrics.
    pub fn uses_mesh_ranking(self) -> bool {
        self != Variant::AF16
    }
    /// Internal strategy on by default.
    pub fn internal_strategy(self) -> bool {
        matches!(self, Variant::AFMeshIS | Variant::AFMeshOLSIS | Variant::AFMeshOLSISBS)
    }
    /// Outer loop strategy on by default.
    pub fn outer_loop_strategy(self) -> bool {
        matches!(self, Variant::AFMeshOLS | Variant::AFMeshOLSIS | Variant::AFMeshOLSISBS)
    }
    /// Boundary strategy on by default.
    pub fn boundary_strategy(self) -> bool {
        self == Variant::AFMeshOLSISBS
    }
}

/// How candidate positions are ranked (seed thesis, section 4.2).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "lowercase")]
pub enum Ranking {
    /// Distance to the first particle only (AF16, Lozano et al. 2016).
    Df,
    /// grainpack's mesh ranking: inside candidates first (max NP, min DF); outside ones by
    /// max NP, then DF in bands of `0.05 r_new`, min PS within a band, then DF. Keeps the
    /// concentric growth of DF and uses PS only between near-equal distances.
    Mesh,
    /// The thesis's order taken literally: inside (max NP, min DF); outside (min PS, max NP,
    /// min DF). Measured here to grow dendrites and lose density (see BENCHMARKS.md); kept
    /// for reproduction studies.
    Thesis,
}

impl Ranking {
    /// Names as written in scenarios.
    pub const NAMES: [&'static str; 3] = ["df", "mesh", "thesis"];
    /// Parse a name.
    pub fn from_name(s: &str) -> Option<Ranking> {
        Some(match s {
            "df" => Ranking::Df,
            "mesh" => Ranking::Mesh,
            "thesis" => Ranking::Thesis,
            _ => return None,
        })
    }
}

/// When OLS relocates around a new polygon on the outer loop: porosity at least
/// `porosity`, or at least `sides` sides (either condition suffices).
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct OlsTrigger {
    pub porosity: Option<f64>,
    pub sides: Option<u32>,
}

impl Default for OlsTrigger {
    fn default() -> Self {
        OlsTrigger { porosity: Some(0.222), sides: Some(5) }
    }
}

/// Post-process densification (seed thesis, section 6.9.0.3): IS over the final mesh,
/// then BS down to `boundary_min_radius`. The size distribution may drift to small radii.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Densify {
    pub holes: bool,
    pub boundary_min_radius: Option<f64>,
}

/// Everything the advancing-front packer needs besides the domain and the PSD.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct AfParams {
    pub variant: Variant,
    /// Candidate ranking (AF16: distance to first; AFMesh variants: the mesh metrics).
    pub ranking: Ranking,
    /// Internal strategy (IS) during generation.
    pub internal_strategy: bool,
    /// Outer loop strategy (OLS) during generation.
    pub outer_loop_strategy: bool,
    /// Boundary strategy (BS) after generation.
    pub boundary_strategy: bool,
    pub ols_trigger: OlsTrigger,
    /// Rejections a front near the boundary may suffer before removal (Algorithm 3).
    pub max_rejections: u32,
    /// grainpack's extension of Algorithm 3: a front that cannot place the drawn radius
    /// but still has room for a disk of `r_min` is kept, up to this many rejections
    /// (0 = the thesis's rule only). A front with no room for `r_min` is removed at once,
    /// since the pack only ever grows around it.
    pub room_rejections: u32,
    /// Size of the newly-rejected queue that forces a flush into the previous queue.
    pub max_queue_size: usize,
    /// Smallest radius BS may add; defaults to the PSD's minimum radius.
    pub boundary_min_radius: Option<f64>,
    pub densify: Option<Densify>,
    /// Metric contact threshold, relative to `r_i + r_j` (default 0.05).
    pub contact_tolerance: f64,
    /// Where the front starts; `None` = the domain's default seed.
    pub seed_position: Option<glam::DVec2>,
    /// grainpack: when a front near the wall has no pair candidate, also try disks
    /// tangent to the front particle and the wall (lets the front through passages
    /// narrower than two disks; see `pack2d::wall`).
    pub wall_candidates: bool,
    /// grainpack: after generation, start a front of its own in every empty region that
    /// still holds two disks of the smallest radius (behind a neck; see `pack2d::reseed`).
    pub reseed: bool,
}

impl AfParams {
    /// The smallest disk any strategy of these parameters may add: the PSD's minimum, or
    /// less for BS and densification. Mesh contact gaps are capped relative to it, and a
    /// container's distance field must serve it.
    pub fn smallest_radius(&self, psd: &crate::psd::Psd) -> f64 {
        let mut r = psd.r_min();
        if self.boundary_strategy {
            r = r.min(self.boundary_min_radius.unwrap_or(r));
        }
        if let Some(d) = self.densify {
            r = r.min(d.boundary_min_radius.or(self.boundary_min_radius).unwrap_or(r));
        }
        r
    }

    /// The thesis's defaults for a variant (section 6.3: maxRejections 6, maxQueueSize 10).
    pub fn for_variant(variant: Variant) -> Self {
        AfParams {
            variant,
            ranking: if variant.uses_mesh_ranking() { Ranking::Mesh } else { Ranking::Df },
            internal_strategy: variant.internal_strategy(),
            outer_loop_strategy: variant.outer_loop_strategy(),
            boundary_strategy: variant.boundary_strategy(),
            ols_trigger: OlsTrigger::default(),
            max_rejections: 6,
            room_rejections: if variant.uses_mesh_ranking() { 12 } else { 0 },
            max_queue_size: 10,
            boundary_min_radius: None,
            densify: None,
            contact_tolerance: crate::tolerance::METRIC_CONTACT_REL,
            seed_position: None,
            wall_candidates: true,
            reseed: true,
        }
    }
}
