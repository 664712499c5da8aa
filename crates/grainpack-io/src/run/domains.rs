//! Containers from a scenario's `[domain]`: the 2D domains of both packers (split into
//! connected components for the advancing front, in a local frame far from the origin) and
//! the 3D containers of XProtoSphere (a mesh read, checked, repaired and given its field; a
//! volume's solid voxels with their distance field).

use crate::error::GrainpackError;
use crate::metrics::{SdfMetrics, VoxelMetrics};
use crate::readers::mesh::{apply_fit_scale, read_mesh};
use crate::readers::volume::SolidVoxels;
use crate::scenario::{DomainSpec, MethodSpec, Scenario, VolumeSpec, XpsSpec};
use grainpack_core::domain::{Box2, Circle, Domain2, Outline, PeriodicCell2, PolygonDomain};
use grainpack_core::domain3::{
    Box3, Cylinder3, Domain3, InsideTest, MeshDefect, MeshReport, MeshSdf, Sphere3, VoxelVolume,
};
use grainpack_core::psd::Psd;
use grainpack_core::{Aabb2, DVec2};
use std::path::Path;

/// A container whose centre is farther from the origin than this many smallest radii is
/// packed in a frame centred on it: beyond about 2.8e4 radii the spacing of doubles
/// exceeds the collision tolerance `r_min * 1e-10`.
pub const LOCAL_FRAME_RADII: f64 = 1.0e4;

/// Default resolution of the discrete fields: cells along the longest side such that a
/// cell is `SDF_CELL_PER_RMIN_*` times the smallest radius, clamped to these bounds.
const SDF_CELLS_3D: (f64, f64) = (32.0, 256.0);
const SDF_CELLS_2D: (f64, f64) = (64.0, 2048.0);
/// 3D: cell = the smallest radius; 2D: half of it.
const SDF_CELL_PER_RMIN_3D: f64 = 1.0;
const SDF_CELL_PER_RMIN_2D: f64 = 0.5;
/// Exact band of the mesh field: up to this multiple of the largest radius (plus a cell).
const SDF_BAND_PER_RMAX: f64 = 2.0;

/// Build a 2D domain from its specification. Polygons and images come back whole (all
/// their components in one distance field); the advancing front splits them with
/// [`af_components`].
pub fn build_domain_2d(scenario: &Scenario) -> Result<Box<dyn Domain2>, GrainpackError> {
    let file = scenario.display_file();
    let core = |e| GrainpackError::core(&file, e);
    match &scenario.domain.spec {
        DomainSpec::Box { min, max } => {
            Ok(Box::new(Box2::new(DVec2::new(min[0], min[1]), DVec2::new(max[0], max[1])).map_err(core)?))
        }
        DomainSpec::Circle { center, radius } => {
            Ok(Box::new(Circle::new(DVec2::new(center[0], center[1]), *radius).map_err(core)?))
        }
        DomainSpec::Polygon { .. } | DomainSpec::Image { .. } => Ok(Box::new(build_polygon_domain(scenario)?)),
        DomainSpec::Periodic { min, max } => {
            Ok(Box::new(PeriodicCell2::new(DVec2::new(min[0], min[1]), DVec2::new(max[0], max[1])).map_err(core)?))
        }
        other => Err(GrainpackError::unsupported(
            &file,
            "domain.type",
            format!(
                "domain type '{}' is a 3D container; 2D packings take box, circle, polygon, image or periodic",
                other.type_name()
            ),
        )),
    }
}

/// The message for a periodic cell reaching the 3D container builder (the packers that
/// take periodic cells build them themselves; this is a mistake of the caller).
fn periodic_refused(file: &str) -> GrainpackError {
    GrainpackError::unsupported(
        file,
        "domain.type",
        "a periodic cell has no walls for this packer to follow: it is packed by method.algorithm = \"xprotosphere\" or \"advancing-front\"".to_string(),
    )
}

/// The smallest radius any 2D packer of the scenario may place (BS and densification
/// may go below the distribution's minimum).
pub(crate) fn smallest_radius(scenario: &Scenario, psd: &Psd) -> f64 {
    match &scenario.method {
        MethodSpec::AdvancingFront(a) => a.smallest_radius(psd),
        _ => psd.r_min(),
    }
}

/// The normalised, validated outline of a polygon or image scenario and the radius range
/// its distance field must serve.
fn polygon_outline(scenario: &Scenario, psd: &Psd) -> Result<(Outline, f64, f64), GrainpackError> {
    let file = scenario.display_file();
    let outline = crate::readers::load_outline(&scenario.domain.spec, Path::new(&file))?;
    Ok((outline, smallest_radius(scenario, psd), psd.r_max()))
}

/// The polygon or image container of a scenario, with distances exact everywhere (not
/// only near the boundary, as the advancing front needs): packers that follow the field
/// deep inside the container (XProtoSphere) need the true distance.
pub fn build_polygon_domain(scenario: &Scenario) -> Result<PolygonDomain, GrainpackError> {
    let file = scenario.display_file();
    let psd = Psd::new(scenario.radii.clone(), 2).map_err(|e| GrainpackError::core(&file, e))?;
    let (outline, r_lo, r_hi) = polygon_outline(scenario, &psd)?;
    Ok(PolygonDomain::new(outline, r_lo, r_hi).map_err(|e| GrainpackError::core(&file, e))?.exact_everywhere())
}

/// The advancing front's container: one domain per connected component, in a frame
/// shifted by `offset` when the container is far from the origin.
pub struct Components {
    pub domains: Vec<Box<dyn Domain2>>,
    /// Packing frame to scenario frame: add `offset` to a packed centre.
    pub offset: DVec2,
    /// Polygons and images: the outline's area and bounding box (scenario frame) and the
    /// holes of all components.
    pub outline: Option<(f64, Option<Aabb2>, usize)>,
}

impl Components {
    /// Area and bounding box (scenario frame) of the whole container.
    pub fn extent(&self) -> (f64, Aabb2) {
        match self.outline {
            Some((a, Some(bb), _)) => (a, bb),
            _ => {
                let bb = self.domains[0].bounding_box();
                (self.domains[0].area(), Aabb2::new(bb.min + self.offset, bb.max + self.offset))
            }
        }
    }
}

/// Split a 2D scenario's container into the advancing front's components (see
/// [`Components`]; far from the origin, see [`LOCAL_FRAME_RADII`]).
pub fn af_components(scenario: &Scenario, psd: &Psd) -> Result<Components, GrainpackError> {
    let file = scenario.display_file();
    let core = |e| GrainpackError::core(&file, e);
    // Far from the origin the spacing of doubles exceeds the collision tolerance
    // (r_min * 1e-10): pack in a frame centred on the container, shift back after.
    let r_lo = smallest_radius(scenario, psd);
    let far = |c: DVec2| c.abs().max_element() > LOCAL_FRAME_RADII * r_lo;
    let mut offset = DVec2::ZERO;
    let mut outline_info = None;
    let domains: Vec<Box<dyn Domain2>> = match &scenario.domain.spec {
        DomainSpec::Polygon { .. } | DomainSpec::Image { .. } => {
            let (mut outline, r_lo, r_hi) = polygon_outline(scenario, psd)?;
            let (area, bb) = (outline.area(), outline.bounding_box());
            if let Some(bb) = bb.filter(|bb| far(bb.center())) {
                offset = bb.center();
                outline.translate(-offset);
            }
            let parts = PolygonDomain::split(&outline, r_lo, r_hi).map_err(core)?;
            outline_info = Some((area, bb, parts.iter().map(|d| d.hole_count()).sum::<usize>()));
            parts.into_iter().map(|c| Box::new(c) as Box<dyn Domain2>).collect()
        }
        DomainSpec::Box { min, max } if far(0.5 * DVec2::new(min[0] + max[0], min[1] + max[1])) => {
            offset = 0.5 * DVec2::new(min[0] + max[0], min[1] + max[1]);
            let (lo, hi) = (DVec2::new(min[0], min[1]) - offset, DVec2::new(max[0], max[1]) - offset);
            vec![Box::new(Box2::new(lo, hi).map_err(core)?)]
        }
        DomainSpec::Circle { center, radius } if far(DVec2::new(center[0], center[1])) => {
            offset = DVec2::new(center[0], center[1]);
            vec![Box::new(Circle::new(DVec2::ZERO, *radius).map_err(core)?)]
        }
        _ => vec![build_domain_2d(scenario)?],
    };
    Ok(Components { domains, offset, outline: outline_info })
}

fn resolution(spec: &XpsSpec, extent: f64, r_min: f64, per_rmin: f64, bounds: (f64, f64)) -> usize {
    match spec.sdf_resolution {
        Some(n) => n.max(4) as usize,
        None => (extent / (per_rmin * r_min)).ceil().clamp(bounds.0, bounds.1) as usize,
    }
}

/// Cells along the longest side of XProtoSphere's discrete field over a 2D container.
pub fn resolution_2d(spec: &XpsSpec, bb: &Aabb2, psd: &Psd) -> usize {
    let ext = (bb.max.x - bb.min.x).max(bb.max.y - bb.min.y);
    resolution(spec, ext, psd.r_min(), SDF_CELL_PER_RMIN_2D, SDF_CELLS_2D)
}

/// A 3D container and what building it reported.
pub struct Built3 {
    pub domain: Box<dyn Domain3>,
    pub mesh_report: Option<MeshReport>,
    pub sdf_stats: Option<SdfMetrics>,
    pub voxels: Option<VoxelMetrics>,
}

/// Build the 3D container of a scenario (mesh: read, check, repair, field).
pub fn build_domain_3d(scenario: &Scenario, spec: &XpsSpec, psd: &Psd) -> Result<Built3, GrainpackError> {
    let file = scenario.display_file();
    let core = |e| GrainpackError::core(&file, e);
    let plain = |d: Box<dyn Domain3>| Built3 { domain: d, mesh_report: None, sdf_stats: None, voxels: None };
    match &scenario.domain.spec {
        DomainSpec::Box { min, max } if min.len() == 3 && max.len() == 3 => {
            Ok(plain(Box::new(Box3::new([min[0], min[1], min[2]], [max[0], max[1], max[2]]).map_err(core)?)))
        }
        DomainSpec::Sphere { center, radius } => Ok(plain(Box::new(Sphere3::new(*center, *radius).map_err(core)?))),
        DomainSpec::Cylinder { center, radius, height } => {
            Ok(plain(Box::new(Cylinder3::new(*center, *radius, *height).map_err(core)?)))
        }
        DomainSpec::Mesh { .. } => build_mesh(scenario, spec, psd),
        DomainSpec::Volume(v) => {
            let (voxels, metrics) = read_voxels(scenario, v)?;
            let volume = VoxelVolume::new(&voxels.solid, voxels.n, v.voxel_size).map_err(core)?;
            if volume.max_distance() < psd.r_min() {
                return Err(too_thin(scenario, v, psd, volume.max_distance()));
            }
            Ok(Built3 { domain: Box::new(volume), mesh_report: None, sdf_stats: None, voxels: Some(metrics) })
        }
        DomainSpec::Periodic { .. } => Err(periodic_refused(&file)),
        other => Err(GrainpackError::unsupported(
            &file,
            "domain.type",
            format!(
                "domain type '{}' is not a 3D container (3D: box, sphere, cylinder, mesh, volume)",
                other.type_name()
            ),
        )),
    }
}

/// The solid voxels of a volume scenario's crop and their counts for `metrics.json`.
pub(crate) fn read_voxels(scenario: &Scenario, v: &VolumeSpec) -> Result<(SolidVoxels, VoxelMetrics), GrainpackError> {
    let voxels = crate::readers::load_volume(v, Path::new(&scenario.display_file()))?;
    let all = voxels.solid.len();
    let metrics = VoxelMetrics {
        voxels: all,
        voxel_shape: voxels.n,
        solid_voxels: voxels.solid_count,
        solid_voxel_fraction: voxels.solid_count as f64 / all as f64,
        voxel_size: v.voxel_size,
    };
    Ok((voxels, metrics))
}

/// The refusal of a volume whose solid phase holds no sphere of the smallest radius.
pub(crate) fn too_thin(scenario: &Scenario, v: &VolumeSpec, psd: &Psd, deepest: f64) -> GrainpackError {
    GrainpackError::unsupported(
        &scenario.display_file(),
        "domain.file",
        format!(
            "{}: the solid phase is too thin for the smallest radius {} (its deepest point is {:.3e} from the surface)",
            v.file.display(),
            psd.r_min(),
            deepest
        ),
    )
}

/// How the inside of a checked mesh is decided, with its defects named in `report`: a
/// clean closed mesh (or one whose crossing parts the scenario allows as they are) by ray
/// parity; a closed mesh whose parts cross as the union of the parts (signed crossings);
/// an open mesh by the generalized winding number, its holes closed.
fn inside_test(report: &mut MeshReport, allow_open: Option<bool>, allow_crossing: Option<bool>) -> InsideTest {
    let mut defects = Vec::new();
    let test = if !report.closed {
        defects.push(format!(
            "the mesh is not closed ({} boundary and {} non-manifold edges): packed where its generalized winding \
             number is at least 1/2, its holes closed{}",
            report.boundary_edges,
            report.nonmanifold_edges,
            if allow_open == Some(true) { "" } else { " (set allow_open = false to refuse it)" }
        ));
        InsideTest::GeneralizedWinding
    } else if report.self_intersecting_pairs > 0 && allow_crossing != Some(true) {
        InsideTest::SignedCrossings
    } else {
        InsideTest::RayParity
    };
    if report.self_intersecting_pairs > 0 {
        defects.push(format!(
            "{} pairs of triangles cross: {}",
            report.self_intersecting_pairs,
            match test {
                InsideTest::RayParity => "every surface, buried ones too, is a wall, and the overlap of the parts is outside",
                _ if allow_crossing.is_none() => {
                    "packed as the union of its parts, every surface a wall (set allow_self_intersection = false to refuse it)"
                }
                _ => "packed as the union of its parts, every surface a wall",
            }
        ));
    }
    report.defects = defects;
    report.inside_test = match test {
        InsideTest::RayParity => "ray_parity",
        InsideTest::SignedCrossings => "signed_crossings",
        InsideTest::GeneralizedWinding => "generalized_winding",
    }
    .to_string();
    test
}

/// A mesh container: read, fitted, checked and repaired, with its signed distance field.
fn build_mesh(scenario: &Scenario, spec: &XpsSpec, psd: &Psd) -> Result<Built3, GrainpackError> {
    let file = scenario.display_file();
    let DomainSpec::Mesh { file: path, fit, scale, allow_open, allow_self_intersection } = &scenario.domain.spec else {
        unreachable!("build_mesh is called for mesh domains")
    };
    let bad = |m: String| GrainpackError::unsupported(&file, "domain.file", format!("{}: {m}", path.display()));
    let loaded = read_mesh(path).map_err(bad)?;
    let mut mesh = loaded.mesh;
    apply_fit_scale(&mut mesh, *fit, *scale).map_err(bad)?;
    let mut report = mesh.check_and_repair(allow_open.unwrap_or(true)).map_err(|e| bad(e.to_string()))?;
    report.welded_vertices = loaded.welded;
    let crossing = mesh.self_intersections();
    report.self_intersecting_pairs = crossing.pairs;
    if let (Some(at), Some(false)) = (crossing.at, *allow_self_intersection) {
        return Err(bad(MeshDefect::SelfIntersecting { pairs: crossing.pairs, at }.to_string()));
    }
    let test = inside_test(&mut report, *allow_open, *allow_self_intersection);
    let (lo, hi) = mesh.bounds();
    let ext = (0..3).map(|a| hi[a] - lo[a]).fold(0.0, f64::max);
    let cells = resolution(spec, ext, psd.r_min(), SDF_CELL_PER_RMIN_3D, SDF_CELLS_3D);
    let band = SDF_BAND_PER_RMAX * psd.r_max() + ext / cells as f64;
    let mut sdf = MeshSdf::build_with(mesh, cells, band, test);
    sdf.set_wall_lists(test != InsideTest::RayParity || report.self_intersecting_pairs == 0);
    if sdf.max_distance() < psd.r_min() {
        return Err(bad(format!(
            "the mesh is too thin for the smallest radius {} (its deepest point is {:.3e} from the surface)",
            psd.r_min(),
            sdf.max_distance()
        )));
    }
    let stats = SdfMetrics::Mesh(sdf.stats.clone());
    Ok(Built3 { domain: Box::new(sdf), mesh_report: Some(report), sdf_stats: Some(stats), voxels: None })
}
