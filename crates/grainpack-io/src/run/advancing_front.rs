//! Runner glue for the 2D advancing front: split the container into components, pack them,
//! and measure the packing with the front's own counters.

use super::domains::{af_components, Components};
use super::RunOutput;
use crate::error::GrainpackError;
use crate::metrics::methods::{DensifyMetrics, FieldLeaves, FrontCounters, InsertionCounts, MemoryBytes, QueueSizes};
use crate::metrics::{
    measure, AdvancingFrontMetrics, AdvancingFrontTimes, ComponentMetrics, DistanceFieldMetrics, DomainMetrics, Times,
};
use crate::scenario::{MethodSpec, Scenario};
use grainpack_core::domain::adf::AdfStats;
use grainpack_core::domain::Domain2;
use grainpack_core::metrics;
use grainpack_core::pack2d::{pack_components, AfParams, AfStats, ComponentResult, Packing2, MIN_COMPONENT_PARTICLES};
use grainpack_core::progress::Progress;
use grainpack_core::psd::Psd;
use grainpack_core::spatial::Periodicity;
use grainpack_core::{Aabb2, DVec2};
use std::time::Instant;

/// Run an advancing-front scenario (2D).
pub fn run_advancing_front(
    scenario: &Scenario,
    params: &AfParams,
    psd: &Psd,
    progress: &dyn Progress,
) -> Result<RunOutput, GrainpackError> {
    let t_total = Instant::now();
    let file = scenario.display_file();
    if scenario.dimension != 2 {
        return Err(GrainpackError::unsupported(
            &file,
            "method.algorithm",
            "advancing-front packs disks (dimension = 2)".into(),
        ));
    }
    let t_setup = Instant::now();
    let parts = af_components(scenario, psd)?;
    let field_stats: Vec<(AdfStats, usize, usize)> = parts
        .domains
        .iter()
        .filter_map(|c| c.as_polygon().map(|p| (*p.field_stats(), p.memory_bytes(), p.segments().len())))
        .collect();
    let setup_s = t_setup.elapsed().as_secs_f64();
    let per_params = params_per_component(scenario, params, &parts)?;
    let refs: Vec<&dyn Domain2> = parts.domains.iter().map(|c| c.as_ref()).collect();
    let t_pack = Instant::now();
    let results = pack_components(&refs, &per_params, psd, scenario.seed, progress)
        .map_err(|e| GrainpackError::core(&file, e))?;
    let pack_s = t_pack.elapsed().as_secs_f64();
    let (mut packed, too_small) = packed_components(&file, &refs, results)?;
    if parts.offset != DVec2::ZERO {
        for (_, p) in packed.iter_mut() {
            for c in p.centers.iter_mut() {
                *c += parts.offset;
            }
        }
    }
    let t_metrics = Instant::now();
    let (area, bb) = parts.extent();
    let domain = DomainMetrics {
        kind: scenario.domain.spec.type_name().to_string(),
        area: Some(area),
        volume: None,
        components: parts.outline.map(|(_, _, holes)| ComponentMetrics {
            components: refs.len(),
            components_packed: packed.len(),
            components_too_small: too_small,
            component_particles: packed.iter().map(|(k, p)| (*k, p.centers.len())).collect(),
            component_time_s: packed
                .iter()
                .map(|(k, p)| (*k, p.stats.generation_s + p.stats.boundary_s + p.stats.densify_s))
                .collect(),
            holes,
            segments: field_stats.iter().map(|(_, _, n)| n).sum::<usize>(),
        }),
        voxels: None,
    };
    // a periodic cell is one domain: its pairs by the minimum image
    let cell = refs[0].periodicity();
    let mut out = measure_af(scenario, domain, bb, psd, &packed, params.contact_tolerance, &cell);
    let metrics_s = t_metrics.elapsed().as_secs_f64();
    if parts.outline.is_some() {
        out.metrics.distance_field = Some(distance_field(&field_stats, psd));
    }
    let mut stats = AfStats::default();
    for (_, p) in &packed {
        stats.accumulate(&p.stats);
    }
    out.metrics.time_s = Times {
        total: t_total.elapsed().as_secs_f64(),
        setup: Some(setup_s),
        packing: Some(pack_s),
        metrics: metrics_s,
        advancing_front: Some(AdvancingFrontTimes {
            generation: stats.generation_s,
            relocation: stats.relocation_s,
            boundary: stats.boundary_s,
            densify: stats.densify_s,
            reseed: stats.reseed_s,
        }),
        xprotosphere: None,
    };
    Ok(out)
}

/// The parameters of each component, in the packing frame: a seed position belongs to the
/// component that contains it, the others start where the front chooses.
fn params_per_component(
    scenario: &Scenario,
    params: &AfParams,
    parts: &Components,
) -> Result<Vec<AfParams>, GrainpackError> {
    let offset = parts.offset;
    let mut params = params.clone();
    if let Some(sp) = params.seed_position.as_mut() {
        *sp -= offset;
    }
    let mut per_params = vec![params.clone(); parts.domains.len()];
    if let Some(sp) = params.seed_position {
        let home = parts.domains.iter().position(|c| c.signed_distance(sp) > 0.0).ok_or_else(|| {
            GrainpackError::unsupported(
                &scenario.display_file(),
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
    Ok(per_params)
}

/// The packed components with their index, and how many were too small; an error when
/// none could be packed.
fn packed_components(
    file: &str,
    refs: &[&dyn Domain2],
    results: Vec<ComponentResult>,
) -> Result<(Vec<(u32, Packing2)>, usize), GrainpackError> {
    let mut packed = Vec::new();
    let mut too_small = Vec::new();
    for (k, r) in results.into_iter().enumerate() {
        match r {
            ComponentResult::Packed(p) => packed.push((k as u32, p)),
            ComponentResult::TooSmall(why) => too_small.push(why),
        }
    }
    if packed.is_empty() {
        let why = too_small.first().cloned().unwrap_or_default();
        let largest = refs.iter().map(|c| c.area()).fold(0.0, f64::max);
        return Err(GrainpackError::core(
            file,
            grainpack_core::CoreError::Domain(format!(
                "no component of the container can hold {MIN_COMPONENT_PARTICLES} particles of the size distribution \
                 ({} component(s), the largest of area {largest}; {why})",
                refs.len()
            )),
        ));
    }
    Ok((packed, too_small.len()))
}

/// The distance fields of the components, summed.
fn distance_field(field_stats: &[(AdfStats, usize, usize)], psd: &Psd) -> DistanceFieldMetrics {
    let sum = |f: &dyn Fn(&AdfStats) -> usize| field_stats.iter().map(|(s, _, _)| f(s)).sum::<usize>();
    DistanceFieldMetrics {
        nodes: sum(&|s| s.nodes),
        leaves: FieldLeaves {
            outer: sum(&|s| s.leaves_outer),
            far: sum(&|s| s.leaves_far),
            affine: sum(&|s| s.leaves_affine),
            exact: sum(&|s| s.leaves_exact),
        },
        candidates: sum(&|s| s.candidates),
        depth: field_stats.iter().map(|(s, _, _)| s.depth).max().unwrap_or(0),
        exact_samples: sum(&|s| s.exact_samples),
        build_s_sum: field_stats.iter().map(|(s, _, _)| s.build_s).sum::<f64>(),
        memory_bytes: field_stats.iter().map(|(_, m, _)| m).sum::<usize>(),
        exact_band: grainpack_core::domain::EXACT_BAND_RADII * psd.r_max(),
    }
}

/// The packed components as one packing (contacts found within each component) and its
/// void polygons.
struct Assembled {
    centers: Vec<[f64; 2]>,
    radii: Vec<f64>,
    component: Vec<u32>,
    contacts: Vec<(u32, u32)>,
    polygons: Vec<Vec<u32>>,
    section: AdvancingFrontMetrics,
    stats: AfStats,
    partial: bool,
}

fn assemble(parts: &[(u32, Packing2)], contact_rel: f64, cell: &Periodicity<2>) -> Assembled {
    let n: usize = parts.iter().map(|(_, p)| p.centers.len()).sum();
    let mut a = Assembled {
        centers: Vec::with_capacity(n),
        radii: Vec::with_capacity(n),
        component: Vec::with_capacity(n),
        contacts: Vec::new(),
        polygons: Vec::new(),
        section: AdvancingFrontMetrics::default(),
        stats: AfStats::default(),
        partial: false,
    };
    let mut porosity_sum = 0.0;
    for (k, p) in parts {
        let off = a.centers.len() as u32;
        let c: Vec<[f64; 2]> = p.centers.iter().map(|c| [c.x, c.y]).collect();
        let pairs = metrics::contacts_in(&c, &p.radii, contact_rel, cell);
        a.contacts.extend(pairs.into_iter().map(|(i, j)| (i + off, j + off)));
        a.centers.extend(c);
        a.radii.extend_from_slice(&p.radii);
        a.component.extend(std::iter::repeat_n(*k, p.centers.len()));
        // polygons around domain holes are not voids: out of the statistics (thesis 6.10.2)
        for (id, f) in p.mesh.faces() {
            a.polygons.push(f.verts.iter().map(|v| v + off).collect());
            if p.hole_faces.binary_search(&id).is_ok() {
                a.section.hole_polygons += 1;
                continue;
            }
            *a.section.polygons.entry(f.sides().to_string()).or_insert(0) += 1;
            porosity_sum += f.porosity();
            a.section.polygon_count += 1;
        }
        a.section.memory_bytes.mesh += p.mesh.memory_bytes();
        a.stats.accumulate(&p.stats);
        a.partial |= p.partial;
    }
    let voids = a.section.polygon_count;
    a.section.polygon_mean_porosity = if voids == 0 { 0.0 } else { porosity_sum / voids as f64 };
    a
}

/// The front's counters as `metrics.json` writes them.
fn fill_counters(section: &mut AdvancingFrontMetrics, stats: &AfStats, radii: &[f64], psd: &Psd, r_mean: f64) {
    section.relocations = stats.relocations;
    section.rollbacks = stats.rollbacks;
    section.queue_sizes = QueueSizes { prev: stats.queue_prev, new: stats.queue_new, prev_max: stats.queue_prev_max };
    let n = radii.len();
    section.densify = (stats.pre_densify_n > 0).then(|| DensifyMetrics {
        particles_before: stats.pre_densify_n,
        particles_added: n as u64 - stats.pre_densify_n,
        mean_radius_before: stats.pre_densify_mean_radius,
        mean_radius_after: r_mean,
        fraction_below_psd_min: radii.iter().filter(|&&r| r < psd.r_min()).count() as f64 / n.max(1) as f64,
    });
    section.insertions = InsertionCounts {
        holes: stats.hole_insertions,
        boundary: stats.boundary_insertions,
        wall: stats.wall_insertions,
        densify_holes: stats.densify_hole_insertions,
        densify_boundary: stats.densify_boundary_insertions,
        reseed: stats.reseed_insertions,
    };
    section.front = FrontCounters {
        iterations: stats.iterations,
        rejected_radii: stats.rejected_radii,
        front_removals: stats.front_removals,
        inside_insertions: stats.inside_insertions,
        reseeded_fronts: stats.reseeded_fronts,
    };
    section.memory_bytes = MemoryBytes { mesh: section.memory_bytes.mesh };
}

fn measure_af(
    scenario: &Scenario,
    domain: DomainMetrics,
    bb: Aabb2,
    psd: &Psd,
    parts: &[(u32, Packing2)],
    contact_rel: f64,
    cell: &Periodicity<2>,
) -> RunOutput {
    let mut a = assemble(parts, contact_rel, cell);
    let (mut m, per) = measure::common(&a.centers, &a.radii, &a.contacts, domain, Some(psd), contact_rel, cell);
    fill_counters(&mut a.section, &a.stats, &a.radii, psd, m.radius.mean);
    m.name = Some(scenario.name.clone());
    m.seed = Some(scenario.seed);
    m.algorithm = Some("advancing-front".into());
    m.variant = match &scenario.method {
        MethodSpec::AdvancingFront(p) => Some(p.variant.name().to_string()),
        MethodSpec::XProtoSphere(_) | MethodSpec::AdvancingFront3(_) => None,
    };
    m.partial = a.partial;
    m.advancing_front = Some(a.section);
    let several = parts.len() > 1 || parts.first().is_some_and(|(k, _)| *k != 0);
    RunOutput {
        dimension: 2,
        centers: a.centers.iter().map(|c| [c[0], c[1], 0.0]).collect(),
        radii: a.radii,
        contacts: a.contacts,
        coordination: per,
        polygons: Some(a.polygons),
        component: several.then_some(a.component),
        bounds: ([bb.min.x, bb.min.y, 0.0], [bb.max.x, bb.max.y, 0.0]),
        metrics: m,
        partial: a.partial,
    }
}
