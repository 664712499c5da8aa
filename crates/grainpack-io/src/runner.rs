//! The scenario runner: build the domain, the size distribution and the packer from a
//! [`Scenario`], run it, compute the metrics, and write what `[output] formats` asks.
//! The CLI and the Python API both go through here, so they produce the same packing for
//! the same scenario and seed.

use crate::error::GrainpackError;
use crate::scenario::{DomainSpec, Format, MethodSpec, Scenario};
use crate::writers::{self, PackingView};
use grainpack_core::domain::adf::AdfStats;
use grainpack_core::domain::{Box2, Circle, Domain2, PolygonDomain};
use grainpack_core::pack2d::{pack_components, AfStats, ComponentResult, Packing2, MIN_COMPONENT_PARTICLES};
use grainpack_core::progress::Progress;
use grainpack_core::psd::{fidelity, Psd};
use grainpack_core::{metrics, DVec2};
use serde_json::{json, Map, Value};
use std::path::{Path, PathBuf};
use std::time::Instant;

/// The built-in default scenario (`grainpack run` without a file): the Bagi (2005) box,
/// uniform radii 0.06-0.42, AFMesh.
pub const DEFAULT_SCENARIO: &str = r#"# grainpack's built-in default: the Bagi (2005) benchmark box with AFMesh
name = "default-bagi2005"
dimension = 2
seed = 1

[domain]
type = "box"
min = [0.0, 0.0]
max = [100.0, 100.0]

[radii]
type = "uniform"
min = 0.06
max = 0.42

[method]
algorithm = "advancing-front"
variant = "AFMesh"

[output]
formats = ["csv", "json", "vtk"]
"#;

/// A finished (or interrupted) run.
#[derive(Debug, Clone)]
pub struct RunOutput {
    /// Spatial dimension (2 or 3).
    pub dimension: u8,
    /// Centres, `z = 0` in 2D.
    pub centers: Vec<[f64; 3]>,
    pub radii: Vec<f64>,
    /// Contacts at the scenario's contact threshold, `i < j`, sorted.
    pub contacts: Vec<(u32, u32)>,
    /// Contacts per particle.
    pub coordination: Vec<u32>,
    /// 2D: the void polygons of the contact mesh as vertex loops.
    pub polygons: Option<Vec<Vec<u32>>>,
    /// Connected component of each particle, when the container has several.
    pub component: Option<Vec<u32>>,
    /// Bounding box of the container.
    pub bounds: ([f64; 3], [f64; 3]),
    /// Everything `metrics.json` holds.
    pub metrics: Value,
    /// True when the run was interrupted before the packer finished.
    pub partial: bool,
}

impl RunOutput {
    /// A view for the writers.
    pub fn view(&self) -> PackingView<'_> {
        PackingView {
            dimension: self.dimension,
            centers: &self.centers,
            radii: &self.radii,
            contacts: &self.contacts,
            coordination: &self.coordination,
            component: self.component.as_deref(),
            polygons: self.polygons.as_deref(),
            density: 2500.0,
            bounds: self.bounds,
        }
    }
}

/// Build a 2D domain from its specification. Polygons and images come back whole (all
/// their components in one distance field); the advancing front splits them with
/// [`PolygonDomain::components`].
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
        other => Err(GrainpackError::unsupported(
            &file,
            "domain.type",
            format!(
                "domain type '{}' is a 3D container; 2D packings take box, circle, polygon or image",
                other.type_name()
            ),
        )),
    }
}

/// A container whose centre is farther from the origin than this many smallest radii is
/// packed in a frame centred on it: beyond about 2.8e4 radii the spacing of doubles
/// exceeds the collision tolerance `r_min * 1e-10`.
pub const LOCAL_FRAME_RADII: f64 = 1.0e4;

/// The smallest radius any 2D packer of the scenario may place (BS and densification
/// may go below the distribution's minimum).
fn smallest_radius(scenario: &Scenario, psd: &Psd) -> f64 {
    match &scenario.method {
        MethodSpec::AdvancingFront(a) => a.smallest_radius(psd),
        _ => psd.r_min(),
    }
}

/// The normalised, validated outline of a polygon or image scenario and the radius range
/// its distance field must serve.
fn polygon_outline(
    scenario: &Scenario,
    psd: &Psd,
) -> Result<(grainpack_core::domain::Outline, f64, f64), GrainpackError> {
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

/// Run a scenario: pack, measure, and return everything (nothing is written here).
pub fn run_scenario(scenario: &Scenario, progress: &dyn Progress) -> Result<RunOutput, GrainpackError> {
    let t_total = Instant::now();
    let file = scenario.display_file();
    crate::estimate::check_resources(scenario, None)?; // too many particles for the memory: refuse now
    let psd = Psd::new(scenario.radii.clone(), scenario.dimension).map_err(|e| GrainpackError::core(&file, e))?;
    match &scenario.method {
        MethodSpec::AdvancingFront(params) => {
            if scenario.dimension != 2 {
                return Err(GrainpackError::unsupported(
                    &file,
                    "method.algorithm",
                    "advancing-front packs disks (dimension = 2)".into(),
                ));
            }
            let t_setup = Instant::now();
            // Far from the origin the spacing of doubles exceeds the collision tolerance
            // (r_min * 1e-10): pack in a frame centred on the container, shift back after.
            let r_lo = smallest_radius(scenario, &psd);
            let far = |c: DVec2| c.abs().max_element() > LOCAL_FRAME_RADII * r_lo;
            let mut offset = DVec2::ZERO;
            // polygons and images: one domain per connected component
            let mut outline_info = None;
            let components: Vec<Box<dyn Domain2>> = match &scenario.domain.spec {
                DomainSpec::Polygon { .. } | DomainSpec::Image { .. } => {
                    let (mut outline, r_lo, r_hi) = polygon_outline(scenario, &psd)?;
                    outline_info = Some((outline.area(), outline.bounding_box(), 0usize));
                    if let Some(bb) = outline.bounding_box().filter(|bb| far(bb.center())) {
                        offset = bb.center();
                        outline.translate(-offset);
                    }
                    let parts =
                        PolygonDomain::split(&outline, r_lo, r_hi).map_err(|e| GrainpackError::core(&file, e))?;
                    if let Some(info) = outline_info.as_mut() {
                        info.2 = parts.iter().map(|d| d.hole_count()).sum::<usize>();
                    }
                    parts.into_iter().map(|c| Box::new(c) as Box<dyn Domain2>).collect()
                }
                DomainSpec::Box { min, max } if far(0.5 * DVec2::new(min[0] + max[0], min[1] + max[1])) => {
                    offset = 0.5 * DVec2::new(min[0] + max[0], min[1] + max[1]);
                    let (lo, hi) = (DVec2::new(min[0], min[1]) - offset, DVec2::new(max[0], max[1]) - offset);
                    vec![Box::new(Box2::new(lo, hi).map_err(|e| GrainpackError::core(&file, e))?)]
                }
                DomainSpec::Circle { center, radius } if far(DVec2::new(center[0], center[1])) => {
                    offset = DVec2::new(center[0], center[1]);
                    vec![Box::new(Circle::new(DVec2::ZERO, *radius).map_err(|e| GrainpackError::core(&file, e))?)]
                }
                _ => vec![build_domain_2d(scenario)?],
            };
            let field_stats: Vec<(AdfStats, usize, usize)> = components
                .iter()
                .filter_map(|c| c.as_polygon().map(|p| (*p.field_stats(), p.memory_bytes(), p.segments().len())))
                .collect();
            let setup_s = t_setup.elapsed().as_secs_f64();
            // a seed position belongs to the component that contains it
            let mut params = params.clone();
            if let Some(sp) = params.seed_position.as_mut() {
                *sp -= offset;
            }
            let mut per_params = vec![params.clone(); components.len()];
            if let Some(sp) = params.seed_position {
                let home = components.iter().position(|c| c.signed_distance(sp) > 0.0).ok_or_else(|| {
                    GrainpackError::unsupported(
                        &file,
                        "domain.seed_position",
                        format!("[{}, {}] is outside the container", sp.x + offset.x, sp.y + offset.y),
                    )
                })?;
                for (k, p) in per_params.iter_mut().enumerate() {
                    if k != home {
                        p.seed_position = None;
                    }
                }
            }
            let refs: Vec<&dyn Domain2> = components.iter().map(|c| c.as_ref()).collect();
            let t_pack = Instant::now();
            let results = pack_components(&refs, &per_params, &psd, scenario.seed, progress)
                .map_err(|e| GrainpackError::core(&file, e))?;
            let pack_s = t_pack.elapsed().as_secs_f64();
            let mut packed = Vec::new();
            let mut too_small = Vec::new();
            for (k, r) in results.into_iter().enumerate() {
                match r {
                    ComponentResult::Packed(p) => packed.push((k as u32, p)),
                    ComponentResult::TooSmall(why) => too_small.push((k, why)),
                }
            }
            if packed.is_empty() {
                let why = too_small.first().map(|(_, w)| w.clone()).unwrap_or_default();
                let largest = refs.iter().map(|c| c.area()).fold(0.0, f64::max);
                return Err(GrainpackError::core(
                    &file,
                    grainpack_core::CoreError::Domain(format!(
                        "no component of the container can hold {MIN_COMPONENT_PARTICLES} particles of the size distribution \
                         ({} component(s), the largest of area {largest}; {why})",
                        refs.len()
                    )),
                ));
            }
            if offset != DVec2::ZERO {
                for (_, p) in packed.iter_mut() {
                    for c in p.centers.iter_mut() {
                        *c += offset;
                    }
                }
            }
            let t_metrics = Instant::now();
            let (area, bb) = match outline_info {
                Some((a, Some(bb), _)) => (a, bb),
                _ => {
                    let bb = refs[0].bounding_box();
                    (refs[0].area(), grainpack_core::Aabb2::new(bb.min + offset, bb.max + offset))
                }
            };
            let mut out = measure_2d(scenario, area, bb, &psd, &packed, params.contact_tolerance);
            let metrics_s = t_metrics.elapsed().as_secs_f64();
            let mut stats = AfStats::default();
            for (_, p) in &packed {
                stats.accumulate(&p.stats);
            }
            if let Some((_, _, holes)) = outline_info {
                let sum = |f: &dyn Fn(&AdfStats) -> usize| field_stats.iter().map(|(s, _, _)| f(s)).sum::<usize>();
                out.metrics["domain"]["components"] = json!(refs.len());
                out.metrics["domain"]["components_packed"] = json!(packed.len());
                out.metrics["domain"]["components_too_small"] = json!(too_small.len());
                out.metrics["domain"]["component_particles"] =
                    json!(packed.iter().map(|(k, p)| (k, p.centers.len())).collect::<Vec<_>>());
                out.metrics["domain"]["component_time_s"] = json!(packed
                    .iter()
                    .map(|(k, p)| (k, p.stats.generation_s + p.stats.boundary_s + p.stats.densify_s))
                    .collect::<Vec<_>>());
                out.metrics["domain"]["holes"] = json!(holes);
                out.metrics["domain"]["segments"] = json!(field_stats.iter().map(|(_, _, n)| n).sum::<usize>());
                out.metrics["distance_field"] = json!({
                    "nodes": sum(&|s| s.nodes),
                    "leaves": {
                        "outer": sum(&|s| s.leaves_outer),
                        "far": sum(&|s| s.leaves_far),
                        "affine": sum(&|s| s.leaves_affine),
                        "exact": sum(&|s| s.leaves_exact),
                    },
                    "candidates": sum(&|s| s.candidates),
                    "depth": field_stats.iter().map(|(s, _, _)| s.depth).max().unwrap_or(0),
                    "exact_samples": sum(&|s| s.exact_samples),
                    "build_s_sum": field_stats.iter().map(|(s, _, _)| s.build_s).sum::<f64>(),
                    "memory_bytes": field_stats.iter().map(|(_, m, _)| m).sum::<usize>(),
                    "exact_band": grainpack_core::domain::EXACT_BAND_RADII * psd.r_max(),
                });
            }
            let times = json!({
                "total": t_total.elapsed().as_secs_f64(),
                "setup": setup_s,
                "packing": pack_s,
                "generation": stats.generation_s,
                "relocation": stats.relocation_s,
                "boundary": stats.boundary_s,
                "densify": stats.densify_s,
                "metrics": metrics_s,
            });
            out.metrics["time_s"] = times;
            Ok(out)
        }
        MethodSpec::XProtoSphere(spec) => crate::run_xps::run_xps(scenario, spec, &psd, progress),
    }
}

fn measure_2d(
    scenario: &Scenario,
    area: f64,
    bb: grainpack_core::Aabb2,
    psd: &Psd,
    parts: &[(u32, Packing2)],
    contact_rel: f64,
) -> RunOutput {
    let n: usize = parts.iter().map(|(_, p)| p.centers.len()).sum();
    let mut centers = Vec::with_capacity(n);
    let mut radii = Vec::with_capacity(n);
    let mut component = Vec::with_capacity(n);
    let mut contacts = Vec::new();
    let mut polygons: Vec<Vec<u32>> = Vec::new();
    let mut sides_count: std::collections::BTreeMap<usize, usize> = Default::default();
    let mut porosity_sum = 0.0;
    let (mut hole_polygons, mut void_polygons) = (0usize, 0usize);
    let mut mesh_bytes = 0;
    let mut stats = AfStats::default();
    let mut partial = false;
    for (k, p) in parts {
        let off = centers.len() as u32;
        centers.extend_from_slice(&p.centers);
        radii.extend_from_slice(&p.radii);
        component.extend(std::iter::repeat_n(*k, p.centers.len()));
        contacts.extend(
            metrics::contacts_2d(&p.centers, &p.radii, contact_rel).into_iter().map(|(a, b)| (a + off, b + off)),
        );
        // polygons around domain holes are not voids: out of the statistics (thesis 6.10.2)
        for (id, f) in p.mesh.faces() {
            polygons.push(f.verts.iter().map(|v| v + off).collect());
            if p.hole_faces.binary_search(&id).is_ok() {
                hole_polygons += 1;
                continue;
            }
            *sides_count.entry(f.sides()).or_insert(0) += 1;
            porosity_sum += f.porosity();
            void_polygons += 1;
        }
        mesh_bytes += p.mesh.memory_bytes();
        stats.accumulate(&p.stats);
        partial |= p.partial;
    }
    let (z, per) = metrics::coordination(n, &contacts);
    let fabric = metrics::fabric_eigenvalues_2d(&centers, &contacts);
    let angles = metrics::contact_angle_histogram_2d(&centers, &contacts, 36);
    let overlap = metrics::overlap_stats_2d(&centers, &radii);
    let density = metrics::density_2d(&radii, area);
    let fid = fidelity(psd, &radii);
    let mut sides = Map::new();
    for (k, v) in sides_count {
        sides.insert(k.to_string(), json!(v));
    }
    let mean_porosity = if void_polygons == 0 { 0.0 } else { porosity_sum / void_polygons as f64 };
    let (rmin, rmax, rmean) = radius_summary(&radii);
    let densify = if stats.pre_densify_n > 0 {
        let below = radii.iter().filter(|&&r| r < psd.r_min()).count();
        json!({
            "particles_before": stats.pre_densify_n,
            "particles_added": n as u64 - stats.pre_densify_n,
            "mean_radius_before": stats.pre_densify_mean_radius,
            "mean_radius_after": rmean,
            "fraction_below_psd_min": below as f64 / n.max(1) as f64,
        })
    } else {
        Value::Null
    };
    let metrics = json!({
        "name": scenario.name,
        "grainpack_version": env!("CARGO_PKG_VERSION"),
        "dimension": 2,
        "seed": scenario.seed,
        "algorithm": "advancing-front",
        "variant": match &scenario.method { MethodSpec::AdvancingFront(a) => a.variant.name(), _ => "" },
        "partial": partial,
        "n": n,
        "domain": { "type": scenario.domain.spec.type_name(), "area": area },
        "density": density,
        "porosity": 1.0 - density,
        "coordination": z,
        "contact_threshold": contact_rel,
        "contacts": contacts.len(),
        "fabric_eigenvalues": fabric,
        "contact_angles": { "bin_width_deg": 10.0, "counts": angles },
        "overlap": { "count": overlap.count, "max_rel": overlap.max_rel, "mean_rel": overlap.mean_rel },
        "psd": fid,
        "radius": { "min": rmin, "max": rmax, "mean": rmean },
        "polygons": sides,
        "polygon_count": void_polygons,
        "hole_polygons": hole_polygons,
        "polygon_mean_porosity": mean_porosity,
        "relocations": stats.relocations,
        "rollbacks": stats.rollbacks,
        "queue_sizes": { "prev": stats.queue_prev, "new": stats.queue_new, "prev_max": stats.queue_prev_max },
        "densify": densify,
        "insertions": {
            "holes": stats.hole_insertions,
            "boundary": stats.boundary_insertions,
            "wall": stats.wall_insertions,
            "densify_holes": stats.densify_hole_insertions,
            "densify_boundary": stats.densify_boundary_insertions,
        },
        "front": {
            "iterations": stats.iterations,
            "rejected_radii": stats.rejected_radii,
            "front_removals": stats.front_removals,
            "inside_insertions": stats.inside_insertions,
        },
        "memory_bytes": { "mesh": mesh_bytes },
    });
    let several = parts.len() > 1 || parts.first().is_some_and(|(k, _)| *k != 0);
    RunOutput {
        dimension: 2,
        centers: centers.iter().map(|c| [c.x, c.y, 0.0]).collect(),
        radii,
        contacts,
        coordination: per,
        polygons: Some(polygons),
        component: several.then_some(component),
        bounds: ([bb.min.x, bb.min.y, 0.0], [bb.max.x, bb.max.y, 0.0]),
        metrics,
        partial,
    }
}

/// The PNG picture's title and container outline (box and circle domains).
fn picture_options(scenario: &Scenario, out: &RunOutput) -> crate::pictures::PictureOptions {
    use crate::pictures::Outline;
    let outline = match &scenario.domain.spec {
        DomainSpec::Box { min, max } if min.len() == 2 => {
            Some(Outline::Rect { min: [min[0], min[1]], max: [max[0], max[1]] })
        }
        DomainSpec::Circle { center, radius } => Some(Outline::Circle { center: *center, radius: *radius }),
        _ => None,
    };
    let things = if out.dimension == 2 { "disks" } else { "spheres" };
    let title = format!(
        "{}: {} {things}, density {:.4}{}",
        scenario.name,
        out.radii.len(),
        out.metrics["density"].as_f64().unwrap_or(f64::NAN),
        if out.partial { " (partial)" } else { "" }
    );
    crate::pictures::PictureOptions { title: Some(title), outline, ..Default::default() }
}

fn radius_summary(r: &[f64]) -> (f64, f64, f64) {
    if r.is_empty() {
        return (0.0, 0.0, 0.0);
    }
    let min = r.iter().copied().fold(f64::INFINITY, f64::min);
    let max = r.iter().copied().fold(f64::NEG_INFINITY, f64::max);
    (min, max, r.iter().sum::<f64>() / r.len() as f64)
}

/// Write `particles.csv`, `metrics.json` and every format the scenario names into `dir`
/// (created if needed). Each file is written atomically. Returns the paths written.
pub fn write_outputs(scenario: &Scenario, out: &RunOutput, dir: &Path) -> Result<Vec<PathBuf>, GrainpackError> {
    std::fs::create_dir_all(dir).map_err(|e| GrainpackError::io(dir, e))?;
    let view = out.view();
    let mut written = Vec::new();
    let mut formats = scenario.output.formats.clone();
    for f in [Format::Csv, Format::Json] {
        if !formats.contains(&f) {
            formats.push(f);
        }
    }
    // metrics.json last, so that a reader seeing it knows the rest is there
    formats.sort_by_key(|f| matches!(f, Format::Json));
    for f in formats {
        let path = match f {
            Format::Csv => dir.join("particles.csv"),
            Format::Json => dir.join("metrics.json"),
            Format::Vtk => dir.join(format!("{}.vtk", scenario.name)),
            Format::Contacts => dir.join("contacts.csv"),
            Format::Liggghts => dir.join(format!("{}.data", scenario.name)),
            Format::Yade => dir.join(format!("{}.yade.txt", scenario.name)),
            Format::Svg => dir.join(format!("{}.svg", scenario.name)),
            Format::Png => dir.join(format!("{}.png", scenario.name)),
        };
        let res = match f {
            Format::Csv => writers::write_particles_csv(&path, &view),
            Format::Json => {
                let mut m = out.metrics.clone();
                m["scenario"] = serde_json::to_value(&scenario.effective).unwrap_or(Value::Null);
                writers::write_json(&path, &m)
            }
            Format::Vtk => writers::write_vtk(&path, &view),
            Format::Contacts => writers::write_contacts_csv(&path, &view),
            Format::Liggghts => writers::write_liggghts(&path, &view),
            Format::Yade => writers::write_yade(&path, &view),
            Format::Svg => writers::write_svg(&path, &view),
            Format::Png => writers::write_png_with(&path, &view, &picture_options(scenario, out)),
        };
        res.map_err(|e| GrainpackError::io(&path, e))?;
        written.push(path);
    }
    Ok(written)
}
