//! Tiled runs (`[parallel]`): one specimen cut into tiles ([`grainpack_core::tiles`]),
//! each packed as a task given the particles its earlier neighbours fixed around it, each
//! written as it finishes to a partition of the Parquet dataset `DIR/particles.parquet/`
//! with its sums in `DIR/tiles/`, and the metrics merged from the tiles.
//!
//! * [`TilePlan`]: the layout and the phases of a scenario;
//! * [`pack_one_tile`]: one task (reads its halo from the neighbours' partitions; a tile
//!   already packed for the same scenario is kept, so a rerun resumes);
//! * [`merge_tiles`]: `metrics.json` (and `particles.csv` when asked) from the tiles;
//! * [`run_tiled_local`]: the local engine, tiles of one phase on a pool of threads.
//!
//! The Dask engine (Python, `grainpack.tiles`) calls the same two functions per task and
//! at the end, so both engines write the same bytes.

mod merge;
mod sums;

pub use merge::merge_tiles;
pub use sums::{tile_sums, TileSums};

use crate::error::GrainpackError;
use crate::metrics::CONTACT_ANGLE_BINS_2D;
use crate::scenario::{MethodSpec, Scenario, XpsSpec};
use crate::writers::{read_tile_parquet, write_tile_parquet};
use grainpack_core::field::Field3;
use grainpack_core::progress::Progress;
use grainpack_core::psd::Psd;
use grainpack_core::tiles::{
    halo_of, tile_seed, Region, TileLayout, BACKFILL_RMAX, HALO_WIDTH_RMAX, MIN_TILE_WIDTH_RMAX, OVERPACK_RMAX,
};
use grainpack_core::{pack2d, pack3d, rng_from_seed, DVec2};
use rayon::prelude::*;
use std::path::{Path, PathBuf};
use std::time::Instant;

/// The dataset folder of a run folder.
pub fn dataset_dir(out: &Path) -> PathBuf {
    out.join("particles.parquet")
}

/// Tile `t`'s partition.
pub fn partition_path(out: &Path, t: usize) -> PathBuf {
    dataset_dir(out).join(format!("part-{t:06}.parquet"))
}

/// Tile `t`'s sums.
pub fn sums_path(out: &Path, t: usize) -> PathBuf {
    out.join("tiles").join(format!("tile-{t:06}.json"))
}

/// The tiles of a scenario: their layout over the container's bounding box and the
/// phases they pack in.
#[derive(Debug, Clone)]
pub struct TilePlan {
    pub dimension: u8,
    /// Lower and upper corners of the container's bounding box (`dimension` numbers).
    pub lo: Vec<f64>,
    pub hi: Vec<f64>,
    pub tiles: Vec<usize>,
    /// Tiles by phase, in packing order.
    pub phases: Vec<Vec<usize>>,
    /// Each tile's neighbours of earlier phases: the tiles whose particles it starts
    /// from, all it waits for.
    pub earlier: Vec<Vec<usize>>,
    /// The scenario's fingerprint (what changes the result; not the engine or workers).
    pub key: String,
}

/// A tiled scenario's container, built once and shared by the tiles a process packs.
pub enum TileContainer {
    Flat(Box<dyn grainpack_core::domain::Domain2>),
    Solid(Box<super::Built3>),
}

impl TileContainer {
    /// Build the container of `scenario`.
    pub fn build(scenario: &Scenario) -> Result<TileContainer, GrainpackError> {
        if scenario.dimension == 2 {
            return Ok(TileContainer::Flat(super::build_domain_2d(scenario)?));
        }
        let file = scenario.display_file();
        let psd = Psd::new(scenario.radii.clone(), scenario.dimension).map_err(|e| GrainpackError::core(&file, e))?;
        Ok(TileContainer::Solid(Box::new(super::build_domain_3d(scenario, &XpsSpec::default(), &psd)?)))
    }

    /// The container's bounding box.
    fn bounds(&self) -> (Vec<f64>, Vec<f64>) {
        match self {
            TileContainer::Flat(d) => {
                let bb = d.bounding_box();
                (vec![bb.min.x, bb.min.y], vec![bb.max.x, bb.max.y])
            }
            TileContainer::Solid(b) => {
                let (lo, hi) = grainpack_core::field::Field::bounds(&Field3(b.domain.as_ref()));
                (lo.to_vec(), hi.to_vec())
            }
        }
    }
}

impl TilePlan {
    /// The plan of `scenario` (which must have `[parallel]`).
    pub fn of(scenario: &Scenario) -> Result<TilePlan, GrainpackError> {
        Ok(Self::with_container(scenario)?.0)
    }

    /// The plan of `scenario` and its container.
    pub fn with_container(scenario: &Scenario) -> Result<(TilePlan, TileContainer), GrainpackError> {
        let file = scenario.display_file();
        let par = scenario.parallel.as_ref().ok_or_else(|| {
            GrainpackError::unsupported(&file, "parallel", "the scenario has no [parallel] table".into())
        })?;
        let container = TileContainer::build(scenario)?;
        let (lo, hi) = container.bounds();
        let core = |e| GrainpackError::core(&file, e);
        let (phases, earlier, width): (_, Vec<Vec<usize>>, _) = if scenario.dimension == 2 {
            let l = TileLayout::new([lo[0], lo[1]], [hi[0], hi[1]], [par.tiles[0], par.tiles[1]]).map_err(core)?;
            (l.phases(), (0..l.len()).map(|t| l.earlier_neighbours(t)).collect(), l.min_width())
        } else {
            let t3 = [par.tiles[0], par.tiles[1], par.tiles[2]];
            let l = TileLayout::new([lo[0], lo[1], lo[2]], [hi[0], hi[1], hi[2]], t3).map_err(core)?;
            (l.phases(), (0..l.len()).map(|t| l.earlier_neighbours(t)).collect(), l.min_width())
        };
        let r_max = Psd::new(scenario.radii.clone(), scenario.dimension).map_err(core)?.r_max();
        let least = MIN_TILE_WIDTH_RMAX * r_max;
        if width < least {
            return Err(GrainpackError::unsupported(
                &file,
                "parallel.tiles",
                format!(
                    "tiles {width} wide are too narrow for radii up to {r_max}: a tile must be at least \
                     {MIN_TILE_WIDTH_RMAX} largest radii ({least}) wide; use fewer tiles"
                ),
            ));
        }
        let plan = TilePlan {
            dimension: scenario.dimension,
            lo,
            hi,
            tiles: par.tiles.clone(),
            phases,
            earlier,
            key: fingerprint(scenario),
        };
        Ok((plan, container))
    }

    /// Number of tiles.
    pub fn len(&self) -> usize {
        self.tiles.iter().product()
    }

    /// Whether there is no tile (never).
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }

    fn layout<const D: usize>(&self) -> TileLayout<D> {
        TileLayout {
            lo: std::array::from_fn(|a| self.lo[a]),
            hi: std::array::from_fn(|a| self.hi[a]),
            tiles: std::array::from_fn(|a| self.tiles[a]),
        }
    }
}

/// FNV-1a over the scenario as written, without what never changes the packing (the
/// engine, scheduler, workers and the output formats).
fn fingerprint(scenario: &Scenario) -> String {
    let mut t = scenario.effective.clone();
    if let Some(toml::Value::Table(p)) = t.get_mut("parallel") {
        for k in ["engine", "scheduler", "workers"] {
            p.remove(k);
        }
    }
    t.remove("output");
    t.remove("reference");
    let text = format!("{}|{}|{}", env!("CARGO_PKG_VERSION"), scenario.seed, toml::to_string(&t).unwrap_or_default());
    let mut h: u64 = 0xcbf2_9ce4_8422_2325;
    for b in text.bytes() {
        h = (h ^ u64::from(b)).wrapping_mul(0x0100_0000_01b3);
    }
    format!("{h:016x}")
}

/// The halo of tile `t`: the particles of its packed earlier neighbours within the halo
/// width of the box it packs in (or inside it), in neighbour order.
fn gather_halo<const D: usize>(
    out: &Path,
    layout: &TileLayout<D>,
    t: usize,
    r_max: f64,
) -> Result<Vec<([f64; D], f64)>, GrainpackError> {
    let g = layout.packing_region(t, OVERPACK_RMAX * r_max, BACKFILL_RMAX * r_max);
    let (lo, hi) = (g.lo, g.hi);
    let mut halo = Vec::new();
    for u in layout.earlier_neighbours(t) {
        let path = partition_path(out, u);
        let (c, r) = read_tile_parquet::<D>(&path)?;
        for i in halo_of(&c, &lo, &hi, HALO_WIDTH_RMAX * r_max) {
            halo.push((c[i], r[i]));
        }
    }
    Ok(halo)
}

/// This process's peak resident memory (`VmHWM` of `/proc/self/status`; Linux only).
pub fn process_peak_bytes() -> Option<u64> {
    let status = std::fs::read_to_string("/proc/self/status").ok()?;
    let line = status.lines().find(|l| l.starts_with("VmHWM:"))?;
    let kib: u64 = line.split_whitespace().nth(1)?.parse().ok()?;
    Some(kib * 1024)
}

/// The sums of tile `t` if it is packed for this scenario (its partition and sums there).
pub fn finished_tile(out: &Path, plan: &TilePlan, t: usize) -> Option<TileSums> {
    let text = std::fs::read_to_string(sums_path(out, t)).ok()?;
    let s: TileSums = serde_json::from_str(&text).ok()?;
    (s.key == plan.key && s.tile == t && partition_path(out, t).is_file()).then_some(s)
}

/// Pack tile `t` of `scenario` into run folder `out` (its earlier neighbours must be
/// packed there), write its partition and its sums, and return the sums. A tile already
/// packed there for the same scenario is not packed again. `Ok(None)`: interrupted
/// (nothing written for this tile).
pub fn pack_one_tile(
    scenario: &Scenario,
    out: &Path,
    t: usize,
    progress: &dyn Progress,
) -> Result<Option<TileSums>, GrainpackError> {
    let (plan, container) = TilePlan::with_container(scenario)?;
    pack_planned_tile(scenario, &plan, &container, out, t, progress)
}

fn pack_planned_tile(
    scenario: &Scenario,
    plan: &TilePlan,
    container: &TileContainer,
    out: &Path,
    t: usize,
    progress: &dyn Progress,
) -> Result<Option<TileSums>, GrainpackError> {
    let file = scenario.display_file();
    if t >= plan.len() {
        return Err(GrainpackError::unsupported(&file, "parallel.tiles", format!("tile {t} of {}", plan.len())));
    }
    if let Some(s) = finished_tile(out, plan, t) {
        return Ok(Some(s));
    }
    let t0 = Instant::now();
    let core = |e| GrainpackError::core(&file, e);
    let psd = Psd::new(scenario.radii.clone(), scenario.dimension).map_err(core)?;
    let mut rng = rng_from_seed(tile_seed(scenario.seed, t));
    for d in [dataset_dir(out), out.join("tiles")] {
        std::fs::create_dir_all(&d).map_err(|e| GrainpackError::io(&d, e))?;
    }
    let mut sums = match (&scenario.method, container) {
        (MethodSpec::AdvancingFront(params), TileContainer::Flat(domain)) => {
            let layout = plan.layout::<2>();
            let halo = gather_halo(out, &layout, t, psd.r_max())?;
            let to2 = |g: Region<2>| pack2d::TileRegion2 {
                lo: DVec2::from(g.lo),
                hi: DVec2::from(g.hi),
                closed: g.closed,
                grow_from: [[None; 2]; 2],
            };
            let (over, back) = (OVERPACK_RMAX * psd.r_max(), BACKFILL_RMAX * psd.r_max());
            let mut region = to2(layout.packing_region(t, over, back));
            // the seams towards the neighbours packed before (odd index along an axis)
            let (ix, own) = (layout.index(t), layout.tile_region(t));
            for (a, &i) in ix.iter().enumerate() {
                if i % 2 == 1 {
                    region.grow_from[a] = [Some(own.lo[a]), (i + 1 < layout.tiles[a]).then_some(own.hi[a])];
                }
            }
            let owned = to2(layout.packing_region(t, 0.0, back));
            let halo2: Vec<(DVec2, f64)> = halo.iter().map(|(c, r)| (DVec2::from(*c), *r)).collect();
            let mut p = params.clone();
            p.seed_position = None;
            let packed = pack2d::pack_tile(domain.as_ref(), &psd, &p, region, owned, &halo2, &mut rng, progress)
                .map_err(core)?;
            if packed.partial {
                return Ok(None);
            }
            let own: Vec<[f64; 2]> = packed.centers.iter().map(|c| [c.x, c.y]).collect();
            write_tile_parquet(&partition_path(out, t), &own, &packed.radii, t)?;
            let all: Vec<[f64; 2]> = halo.iter().map(|h| h.0).chain(own.iter().copied()).collect();
            let radii: Vec<f64> = halo.iter().map(|h| h.1).chain(packed.radii.iter().copied()).collect();
            let mut s = tile_sums(&all, &radii, halo.len(), params.contact_tolerance, CONTACT_ANGLE_BINS_2D);
            s.polygon_sides = packed.polygon_sides;
            s
        }
        (MethodSpec::AdvancingFront3(spec), TileContainer::Solid(built)) => {
            let layout = plan.layout::<3>();
            let halo = gather_halo(out, &layout, t, psd.r_max())?;
            let field = Field3(built.domain.as_ref());
            let h4: Vec<[f64; 4]> = halo.iter().map(|(c, r)| [c[0], c[1], c[2], *r]).collect();
            let mut p = spec.params.clone();
            p.seed_position = None;
            let (over, back) = (OVERPACK_RMAX * psd.r_max(), BACKFILL_RMAX * psd.r_max());
            let (region, owned) = (layout.packing_region(t, over, back), layout.packing_region(t, 0.0, back));
            let packed = pack3d::pack_tile(&field, &psd, &p, region, owned, &h4, &mut rng, progress).map_err(core)?;
            if packed.partial {
                return Ok(None);
            }
            write_tile_parquet(&partition_path(out, t), &packed.centers, &packed.radii, t)?;
            let all: Vec<[f64; 3]> = halo.iter().map(|h| h.0).chain(packed.centers.iter().copied()).collect();
            let radii: Vec<f64> = halo.iter().map(|h| h.1).chain(packed.radii.iter().copied()).collect();
            tile_sums(&all, &radii, halo.len(), spec.contact_tolerance, 0)
        }
        _ => {
            return Err(GrainpackError::unsupported(
                &file,
                "parallel",
                "tiles are packed by the advancing front of the scenario's dimension".into(),
            ))
        }
    };
    sums.key = plan.key.clone();
    sums.tile = t;
    sums.seconds = t0.elapsed().as_secs_f64();
    sums.peak_bytes = process_peak_bytes();
    let path = sums_path(out, t);
    let text = serde_json::to_string_pretty(&sums).map_err(|e| GrainpackError::io(&path, std::io::Error::other(e)))?;
    crate::atomic::write_atomic(&path, |w| w.write_all(text.as_bytes())).map_err(|e| GrainpackError::io(&path, e))?;
    Ok(Some(sums))
}

/// A tile's progress: the run's cancellation, not its counts (the engine counts tiles).
struct CancelOnly<'a>(&'a dyn Progress);

impl Progress for CancelOnly<'_> {
    fn cancelled(&self) -> bool {
        self.0.cancelled()
    }
}

/// The local engine: every phase in turn, its tiles on `workers` threads (default: the
/// machine's), then the merge. Returns the paths written; an interruption keeps the
/// finished tiles (a rerun resumes from them) and reports [`GrainpackError::Interrupted`].
pub fn run_tiled_local(
    scenario: &Scenario,
    out: &Path,
    workers: Option<usize>,
    progress: &dyn Progress,
) -> Result<Vec<PathBuf>, GrainpackError> {
    let (plan, container) = TilePlan::with_container(scenario)?;
    let threads = workers
        .or(scenario.parallel.as_ref().and_then(|p| p.workers))
        .unwrap_or_else(|| std::thread::available_parallelism().map_or(1, |n| n.get()));
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(threads)
        .build()
        .map_err(|e| GrainpackError::io(out, std::io::Error::other(e)))?;
    let total = plan.len() as u64;
    let done = std::sync::atomic::AtomicU64::new(0);
    for phase in &plan.phases {
        let results: Vec<Result<Option<TileSums>, GrainpackError>> = pool.install(|| {
            phase
                .par_iter()
                .with_max_len(1)
                .map(|&t| {
                    let r = pack_planned_tile(scenario, &plan, &container, out, t, &CancelOnly(progress));
                    let k = done.fetch_add(1, std::sync::atomic::Ordering::Relaxed) + 1;
                    progress.update("tiles", k, total);
                    if progress.cancelled() {
                        return Ok(None);
                    }
                    r
                })
                .collect()
        });
        let mut stopped = false;
        for r in results {
            stopped |= r?.is_none();
        }
        if stopped || progress.cancelled() {
            return Err(GrainpackError::Interrupted);
        }
    }
    merge_tiles(scenario, out, Some(threads), crate::scenario::Engine::Local)
}
