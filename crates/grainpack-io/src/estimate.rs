//! Resource sanity: how many particles a scenario asks for and how much memory the run
//! would need, checked before any packing so that an absurd scenario (a huge box with tiny
//! radii) is refused at once instead of exhausting the machine.
//!
//! particles ~ density x domain measure / mean particle measure (the PSD's `E[pi r^2]` or
//! `E[4/3 pi r^3]`), with the densities the packers reach ([`DENSITY_2D`], [`DENSITY_3D`]);
//! peak memory ~ particles x [`BYTES_PER_DISK`] or [`BYTES_PER_SPHERE`].
//!
//! The domain measure is exact for boxes, circles, spheres and cylinders; polygons use the
//! loaded outline's area, images the solid pixel count; meshes are not estimated here (no
//! measure without reading the mesh). When a file cannot be read the estimate is skipped:
//! the loader reports the problem with its own message.
//!
//! XProtoSphere's discrete distance field is sized by the smallest radius within fixed
//! bounds, unless `method.sdf_resolution` sets its cells along the longest side: that field
//! is checked against the memory too ([`field_estimate`]).

use crate::readers;
use crate::scenario::{DomainSpec, MethodSpec, Scenario};
use crate::GrainpackError;
use grainpack_core::psd::Psd;
use std::f64::consts::PI;
use std::path::Path;

/// Packing density assumed in 2D (the advancing front reaches 0.83-0.90).
pub const DENSITY_2D: f64 = 0.9;
/// Packing density assumed in 3D (random close packing is about 0.64; 0.7 errs high).
pub const DENSITY_3D: f64 = 0.7;
/// Peak bytes per disk of the 2D advancing front, measured at 1M disks (particles, grid,
/// contact mesh, queues, metrics), about 350 B.
pub const BYTES_PER_DISK: f64 = 350.0;
/// Peak bytes per sphere assumed for 3D: a conservative figure (centres, radii, grid,
/// neighbour lists, relaxation state) pending a measurement of the 3D packer.
pub const BYTES_PER_SPHERE: f64 = 600.0;

/// Peak bytes per node of the 3D mesh distance field: distance and closest triangle, in
/// the build's slabs and in the field, the sign pass and the signed copy.
pub const BYTES_PER_FIELD_NODE_3D: f64 = 24.0;
/// Bytes per node of the 2D sampled distance field (one f64).
pub const BYTES_PER_FIELD_NODE_2D: f64 = 8.0;
/// Nodes a distance field adds to the cells of a side (padding and the closing node).
const FIELD_PAD_NODES: f64 = 5.0;

/// What a scenario is expected to need.
#[derive(Debug, Clone, PartialEq)]
pub struct Estimate {
    pub dimension: u8,
    /// Area (2D) or volume (3D) to fill.
    pub measure: f64,
    /// Where `measure` came from ("box", "outline area", "solid pixels", ...).
    pub measure_source: &'static str,
    /// Mean particle area or volume of the size distribution.
    pub mean_particle: f64,
    /// Expected number of particles.
    pub particles: f64,
    /// Expected peak memory in bytes.
    pub bytes: f64,
}

impl Estimate {
    /// From a measure and a mean particle measure.
    pub fn new(dimension: u8, measure: f64, measure_source: &'static str, mean_particle: f64) -> Self {
        let (density, per) = if dimension == 2 { (DENSITY_2D, BYTES_PER_DISK) } else { (DENSITY_3D, BYTES_PER_SPHERE) };
        let particles = density * measure / mean_particle;
        Estimate { dimension, measure, measure_source, mean_particle, particles, bytes: particles * per }
    }

    /// "about 2.9e15 particles (box area 1e12 / mean disk area 3.1e-4 at density 0.9)".
    pub fn describe(&self) -> String {
        let (m, p, d) = if self.dimension == 2 {
            ("area", "disk area", DENSITY_2D)
        } else {
            ("volume", "sphere volume", DENSITY_3D)
        };
        format!(
            "about {} particles ({} {m} {} / mean {p} {} at density {d})",
            count(self.particles),
            self.measure_source,
            num(self.measure),
            num(self.mean_particle)
        )
    }
}

fn count(x: f64) -> String {
    if x < 1e7 {
        format!("{}", x.round())
    } else {
        format!("{x:.2e}")
    }
}

fn num(x: f64) -> String {
    if (1e-3..1e7).contains(&x.abs()) {
        format!("{}", (x * 1e4).round() / 1e4)
    } else {
        format!("{x:.3e}")
    }
}

/// Bytes in words: "1.5 GiB", "300 MiB".
pub fn bytes(b: f64) -> String {
    const GIB: f64 = (1u64 << 30) as f64;
    if b >= 1e6 * GIB {
        format!("{:.2e} GiB", b / GIB)
    } else if b >= GIB {
        format!("{:.1} GiB", b / GIB)
    } else {
        format!("{:.0} MiB", b / (1u64 << 20) as f64)
    }
}

/// The scenario's estimate, or `None` when it cannot be told cheaply (meshes, volumes, unreadable
/// files, a size distribution the packer will refuse anyway).
pub fn estimate(scenario: &Scenario) -> Option<Estimate> {
    let psd = Psd::new(scenario.radii.clone(), scenario.dimension).ok()?;
    let mean = psd.mean_measure();
    if !(mean > 0.0 && mean.is_finite()) {
        return None;
    }
    let (measure, source) = domain_measure(&scenario.domain.spec, scenario.file.as_deref())?;
    Some(Estimate::new(scenario.dimension, measure, source, mean))
}

/// The domain's area or volume, when cheap to tell.
fn domain_measure(spec: &DomainSpec, file: Option<&Path>) -> Option<(f64, &'static str)> {
    Some(match spec {
        DomainSpec::Box { min, max } => (min.iter().zip(max).map(|(a, b)| b - a).product(), "box"),
        DomainSpec::Periodic { min, max } => (min.iter().zip(max).map(|(a, b)| b - a).product(), "periodic"),
        DomainSpec::Circle { radius, .. } => (PI * radius * radius, "circle"),
        DomainSpec::Sphere { radius, .. } => (4.0 / 3.0 * PI * radius.powi(3), "sphere"),
        DomainSpec::Cylinder { radius, height, .. } => (PI * radius * radius * height, "cylinder"),
        DomainSpec::Polygon { .. } => {
            let o = readers::load_outline(spec, file.unwrap_or(Path::new("<inline>"))).ok()?;
            (o.area(), "polygon")
        }
        DomainSpec::Image { file, solid, pixel_size, raw } => {
            let grey = match raw {
                Some(layout) => readers::raw::read(file, layout),
                None => readers::image::read(file),
            }
            .ok()?;
            let field = grey.solid_field(*solid).ok()?;
            let n = field.values.iter().filter(|&&v| v > 0.0).count();
            (n as f64 * pixel_size * pixel_size, "image solid")
        }
        DomainSpec::Mesh { .. } | DomainSpec::Volume(_) => return None,
    })
}

/// `MemAvailable` from /proc/meminfo in bytes (`None` where it cannot be read).
pub fn mem_available() -> Option<u64> {
    let text = std::fs::read_to_string("/proc/meminfo").ok()?;
    let line = text.lines().find(|l| l.starts_with("MemAvailable:"))?;
    let kb: u64 = line.split_whitespace().nth(1)?.parse().ok()?;
    kb.checked_mul(1024)
}

/// Refuses `est` when it needs more memory than `available` or more particles than
/// `max_particles`.
pub fn check_estimate(
    file: &str,
    est: &Estimate,
    available: Option<u64>,
    max_particles: Option<u64>,
) -> Result<(), GrainpackError> {
    if let Some(max) = max_particles {
        if est.particles > max as f64 {
            return Err(GrainpackError::resources(
                file,
                "--max-particles",
                format!("the run would pack {}, more than the limit of {max}", est.describe()),
            ));
        }
    }
    if let Some(avail) = available {
        if est.bytes > avail as f64 {
            return Err(GrainpackError::resources(
                file,
                "domain",
                format!(
                    "the run would pack {} and need about {} of memory (~{} B per particle), but only {} is available; \
                     use a smaller domain or larger radii",
                    est.describe(),
                    bytes(est.bytes),
                    if est.dimension == 2 { BYTES_PER_DISK } else { BYTES_PER_SPHERE },
                    bytes(avail as f64)
                ),
            ));
        }
    }
    Ok(())
}

/// The discrete distance field an explicit `method.sdf_resolution = n` asks for:
/// `(n, nodes, peak bytes)`, an upper bound (every side as long as the longest). `None`
/// without the key, for the advancing front, and for 3D primitives (exact, no field).
pub fn field_estimate(scenario: &Scenario) -> Option<(u32, f64, f64)> {
    let MethodSpec::XProtoSphere(x) = &scenario.method else { return None };
    let n = x.sdf_resolution?;
    if scenario.dimension == 3 && !matches!(scenario.domain.spec, DomainSpec::Mesh { .. }) {
        return None;
    }
    // the runner gives the field at least 4 cells
    let side = f64::from(n.max(4)) + FIELD_PAD_NODES;
    let (nodes, per) = if scenario.dimension == 3 {
        (side.powi(3), BYTES_PER_FIELD_NODE_3D)
    } else {
        (side.powi(2), BYTES_PER_FIELD_NODE_2D)
    };
    Some((n, nodes, nodes * per))
}

/// Refuses a distance field ([`field_estimate`]) that needs more memory than `available`.
pub fn check_field(file: &str, field: (u32, f64, f64), available: Option<u64>) -> Result<(), GrainpackError> {
    let (n, nodes, need) = field;
    match available {
        Some(avail) if need > avail as f64 => Err(GrainpackError::resources(
            file,
            "method.sdf_resolution",
            format!(
                "a distance field of {n} cells along the longest side has up to {} nodes and needs about {} of memory, \
                 but only {} is available; use a smaller sdf_resolution (without it the field follows the smallest radius)",
                count(nodes),
                bytes(need),
                bytes(avail as f64)
            ),
        )),
        _ => Ok(()),
    }
}

/// Refuses a scenario that would need more memory than is available, or more particles
/// than `max_particles`; does nothing when no estimate can be made.
pub fn check_resources(scenario: &Scenario, max_particles: Option<u64>) -> Result<(), GrainpackError> {
    let available = mem_available();
    if let Some(field) = field_estimate(scenario) {
        check_field(&scenario.display_file(), field, available)?;
    }
    match estimate(scenario) {
        Some(est) => check_estimate(&scenario.display_file(), &est, available, max_particles),
        None => Ok(()),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::parse_scenario;

    fn scenario(domain: &str, radii: &str) -> Scenario {
        let text =
            format!("dimension = 2\n[domain]\n{domain}\n[radii]\n{radii}\n[method]\nalgorithm = \"advancing-front\"\n");
        parse_scenario(&text, None, Path::new("."), &[]).unwrap()
    }

    #[test]
    fn estimate_of_a_box() {
        let s = scenario("type = \"box\"\nmin = [0.0, 0.0]\nmax = [100.0, 100.0]", "type = \"constant\"\nvalue = 0.5");
        let e = estimate(&s).unwrap();
        let want = 0.9 * 1e4 / (PI * 0.25);
        assert!((e.particles - want).abs() < 1e-6 * want);
        assert!((e.bytes - want * BYTES_PER_DISK).abs() < 1e-3 * want);
        assert!(e.describe().contains("box area 10000"), "{}", e.describe());
    }

    #[test]
    fn polygon_estimate_uses_the_outline_area() {
        let s = scenario(
            "type = \"polygon\"\nrings = [[[0.0, 0.0], [10.0, 0.0], [10.0, 10.0], [0.0, 10.0]], [[2.0, 2.0], [4.0, 2.0], [4.0, 4.0], [2.0, 4.0]]]",
            "type = \"constant\"\nvalue = 0.5",
        );
        assert_eq!(estimate(&s).unwrap().measure, 96.0);
    }

    #[test]
    fn huge_runs_are_refused_with_the_estimate() {
        let s = scenario(
            "type = \"box\"\nmin = [0.0, 0.0]\nmax = [1e6, 1e6]",
            "type = \"uniform\"\nmin = 0.01\nmax = 0.02",
        );
        let e = estimate(&s).unwrap();
        let err = check_estimate("big.toml", &e, Some(8 << 30), None).unwrap_err();
        assert!(err.is_input_error());
        let m = err.to_string();
        assert!(
            m.starts_with("big.toml: domain: the run would pack about ") && m.contains("8.0 GiB is available"),
            "{m}"
        );
        let err = check_estimate("big.toml", &e, None, Some(1000)).unwrap_err();
        assert!(err.to_string().contains("--max-particles") && err.to_string().contains("limit of 1000"), "{err}");
        // A normal run passes, with or without a memory figure.
        let small =
            scenario("type = \"circle\"\ncenter = [0.0, 0.0]\nradius = 10.0", "type = \"constant\"\nvalue = 0.5");
        let e = estimate(&small).unwrap();
        assert!(check_estimate("s.toml", &e, Some(1 << 30), Some(10_000)).is_ok());
        assert!(check_estimate("s.toml", &e, None, None).is_ok());
    }

    #[test]
    fn huge_distance_fields_are_refused() {
        let xps = |dim: u8, domain: &str, res: &str| {
            let text = format!(
                "dimension = {dim}\n[domain]\n{domain}\n[radii]\ntype = \"constant\"\nvalue = 0.5\n[method]\nalgorithm = \"xprotosphere\"\n{res}\n"
            );
            parse_scenario(&text, None, Path::new("."), &[]).unwrap()
        };
        let square = "type = \"box\"\nmin = [0.0, 0.0]\nmax = [10.0, 10.0]";
        let s = xps(2, square, "sdf_resolution = 4294967295");
        let (n, nodes, need) = field_estimate(&s).unwrap();
        assert_eq!(n, u32::MAX);
        assert!((nodes - 4294967300f64.powi(2)).abs() < 1e-6 * nodes && need == nodes * BYTES_PER_FIELD_NODE_2D);
        let err = check_field("f.toml", (n, nodes, need), Some(64 << 30)).unwrap_err();
        assert!(err.is_input_error());
        let m = err.to_string();
        assert!(
            m.starts_with("f.toml: method.sdf_resolution: a distance field of 4294967295 cells along the longest side"),
            "{m}"
        );
        assert!(m.contains("but only 64.0 GiB is available"), "{m}");
        // a mesh in 3D: n^3 nodes; a field that fits passes; no memory figure, no refusal
        let dir = tempfile::tempdir().unwrap();
        std::fs::write(
            dir.path().join("t.obj"),
            "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 0 0 1\nf 1 3 2\nf 1 2 4\nf 1 4 3\nf 2 3 4\n",
        )
        .unwrap();
        let text = "dimension = 3\n[domain]\ntype = \"mesh\"\nfile = \"t.obj\"\n[radii]\ntype = \"constant\"\nvalue = 0.05\n[method]\nalgorithm = \"xprotosphere\"\nsdf_resolution = 2000\n";
        let s = parse_scenario(text, None, dir.path(), &[]).unwrap();
        let f = field_estimate(&s).unwrap();
        assert!((f.1 - 2005f64.powi(3)).abs() < 1.0);
        assert!(check_field("m.toml", f, Some(64 << 30)).is_err());
        assert!(check_field("m.toml", f, None).is_ok());
        let f = field_estimate(&xps(2, square, "sdf_resolution = 512")).unwrap();
        assert!(check_field("f.toml", f, Some(1 << 30)).is_ok());
        // no key, the advancing front, or a 3D primitive: no field to check
        assert!(field_estimate(&xps(2, square, "")).is_none());
        let ball = "type = \"sphere\"\ncenter = [0.0, 0.0, 0.0]\nradius = 5.0";
        assert!(field_estimate(&xps(3, ball, "sdf_resolution = 4294967295")).is_none());
        assert!(field_estimate(&scenario(square, "type = \"constant\"\nvalue = 0.5")).is_none());
    }

    #[test]
    fn meminfo_is_read_on_linux() {
        if cfg!(target_os = "linux") {
            assert!(mem_available().is_some_and(|b| b > 0));
        }
    }
}
