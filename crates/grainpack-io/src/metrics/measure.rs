//! The metrics every packing has, from its particles alone: what runs share and what
//! [`measure`] gives for particles that came from elsewhere.

use super::record::{ContactAngles, DomainMetrics, Metrics, RadiusSummary, Times};
use crate::error::GrainpackError;
use crate::readers::mesh::{apply_fit_scale, read_mesh};
use crate::scenario::DomainSpec;
use grainpack_core::metrics;
use grainpack_core::psd::{fidelity, Psd};
use grainpack_core::spatial::Periodicity;
use std::path::Path;
use std::time::Instant;

/// Bins of the 2D contact direction histogram over `[0, 360)` degrees.
pub const CONTACT_ANGLE_BINS_2D: usize = 36;
pub(crate) const CONTACT_ANGLE_BINS: usize = CONTACT_ANGLE_BINS_2D;

/// The container of particles to measure.
#[derive(Debug, Clone, Copy)]
pub enum Container<'a> {
    /// A scenario's `[domain]`; files (polygon, image, mesh) are read, and `file` names
    /// the scenario in messages (`<inline>` will do).
    Domain { spec: &'a DomainSpec, file: &'a Path },
    /// A container known by its area (2D) or volume (3D) only.
    Measure(f64),
}

/// The periodic cell of a `periodic` domain in dimension `D` (open space for every other
/// container, and for a cell of another dimension).
pub fn periodicity_of<const D: usize>(spec: &DomainSpec) -> Periodicity<D> {
    match spec {
        DomainSpec::Periodic { min, max } if min.len() == D && max.len() == D => {
            Periodicity::cell(std::array::from_fn(|a| min[a]), std::array::from_fn(|a| max[a])).unwrap_or_default()
        }
        _ => Periodicity::open(),
    }
}

impl Container<'_> {
    /// How space wraps in the container (a `periodic` domain's cell, else open).
    pub fn periodicity<const D: usize>(&self) -> Periodicity<D> {
        match self {
            Container::Domain { spec, .. } => periodicity_of(spec),
            Container::Measure(_) => Periodicity::open(),
        }
    }

    /// The `domain` section of the container: its type and area (2D) or volume (3D).
    pub fn describe(&self, dimension: u8) -> Result<DomainMetrics, GrainpackError> {
        let (kind, m) = match self {
            Container::Domain { spec, file } => (spec.type_name(), domain_measure(spec, file)?),
            Container::Measure(m) => ("measure", *m),
        };
        let flat = dimension == 2;
        Ok(DomainMetrics {
            kind: kind.to_string(),
            area: flat.then_some(m),
            volume: (!flat).then_some(m),
            components: None,
        })
    }
}

/// Area (2D) or volume (3D) of a scenario's container.
pub(crate) fn domain_measure(spec: &DomainSpec, file: &Path) -> Result<f64, GrainpackError> {
    use std::f64::consts::PI;
    let name = file.display().to_string();
    Ok(match spec {
        DomainSpec::Box { min, max } | DomainSpec::Periodic { min, max } => {
            min.iter().zip(max).map(|(a, b)| b - a).product()
        }
        DomainSpec::Circle { radius, .. } => PI * radius * radius,
        DomainSpec::Sphere { radius, .. } => 4.0 / 3.0 * PI * radius.powi(3),
        DomainSpec::Cylinder { radius, height, .. } => PI * radius * radius * height,
        DomainSpec::Polygon { .. } | DomainSpec::Image { .. } => crate::readers::load_outline(spec, file)?.area(),
        DomainSpec::Mesh { file: path, fit, scale, .. } => {
            let bad = |m: String| GrainpackError::unsupported(&name, "domain.file", format!("{}: {m}", path.display()));
            let mut mesh = read_mesh(path).map_err(bad)?.mesh;
            apply_fit_scale(&mut mesh, *fit, *scale).map_err(bad)?;
            mesh.signed_volume().abs()
        }
    })
}

/// The metrics shared by every packing, with `contacts` already found (a run with several
/// components finds them per component). Returns the record (no method sections, times
/// left for the caller) and the contacts per particle.
pub(crate) fn common<const D: usize>(
    centers: &[[f64; D]],
    radii: &[f64],
    contacts: &[(u32, u32)],
    domain: DomainMetrics,
    target: Option<&Psd>,
    contact_threshold: f64,
    cell: &Periodicity<D>,
) -> (Metrics, Vec<u32>) {
    let n = radii.len();
    let (z, per) = metrics::coordination(n, contacts);
    let measure = domain.area.or(domain.volume).unwrap_or(f64::NAN);
    let density = metrics::solid_fraction::<D>(radii, measure);
    let contact_angles = (D == 2).then(|| {
        let c2: Vec<[f64; 2]> = centers.iter().map(|c| [c[0], c[1]]).collect();
        let lens = cell.lengths();
        let cell2 = match cell.bounds() {
            Some((lo, _)) => Periodicity::cell([lo[0], lo[1]], [lo[0] + lens[0], lo[1] + lens[1]]).ok(),
            None => None,
        }
        .unwrap_or_default();
        let counts = metrics::contact_angle_histogram_2d_in(&c2, contacts, CONTACT_ANGLE_BINS, &cell2);
        ContactAngles { bin_width_deg: 360.0 / CONTACT_ANGLE_BINS as f64, counts }
    });
    let m = Metrics {
        grainpack_version: env!("CARGO_PKG_VERSION").to_string(),
        dimension: D as u8,
        n,
        domain,
        density,
        porosity: 1.0 - density,
        coordination: z,
        contact_threshold,
        contacts: contacts.len(),
        fabric_eigenvalues: metrics::fabric_eigenvalues_in(centers, contacts, cell).to_vec(),
        contact_angles,
        overlap: metrics::overlap_stats_in(centers, radii, cell),
        psd: target.and_then(|p| fidelity(p, radii)),
        radius: RadiusSummary::of(radii),
        ..Metrics::default()
    };
    (m, per)
}

/// Metrics of particles that came from elsewhere (a YADE or LIGGGHTS dump, another
/// packer): the same [`Metrics`] a run writes, without the sections of a method.
///
/// # Parameters
/// * `dimension`: 2 (disks, `z` ignored) or 3 (spheres);
/// * `centers`: particle centres `[x, y, z]`;
/// * `radii`: particle radii, one per centre, all `>= 0` and finite;
/// * `container`: the container, for the solid fraction;
/// * `target`: the size distribution the radii were drawn from, for `psd` (fidelity);
/// * `contact_tolerance`: relative gap below which two particles touch (`0.05` is
///   [`grainpack_core::tolerance::METRIC_CONTACT_REL`]).
///
/// # Errors
/// A dimension other than 2 or 3, lengths that differ, invalid radii or tolerance, or a
/// container file that cannot be read.
///
/// ```
/// use grainpack_io::metrics::{measure, Container};
/// // two touching unit disks in a 4 x 2 box
/// let m = measure(2, &[[1.0, 1.0, 0.0], [3.0, 1.0, 0.0]], &[1.0, 1.0], Container::Measure(8.0), None, 0.05).unwrap();
/// assert_eq!((m.n, m.contacts, m.coordination), (2, 1, 1.0));
/// assert!((m.density - std::f64::consts::PI / 4.0).abs() < 1e-15);
/// assert_eq!(m.fabric_eigenvalues, vec![0.0, 1.0]);
/// assert!(m.algorithm.is_none() && m.advancing_front.is_none() && m.xprotosphere.is_none());
/// ```
pub fn measure(
    dimension: u8,
    centers: &[[f64; 3]],
    radii: &[f64],
    container: Container<'_>,
    target: Option<&Psd>,
    contact_tolerance: f64,
) -> Result<Metrics, GrainpackError> {
    Ok(measure_with_contacts(dimension, centers, radii, container, target, contact_tolerance)?.metrics)
}

/// What [`measure_with_contacts`] finds.
#[derive(Debug, Clone)]
pub struct Measured {
    pub metrics: Metrics,
    /// Contacts `(i, j)`, `i < j`, sorted.
    pub contacts: Vec<(u32, u32)>,
    /// Contacts per particle.
    pub coordination: Vec<u32>,
}

/// [`measure`], also returning the contacts and the contacts per particle, for writers and
/// pictures.
pub fn measure_with_contacts(
    dimension: u8,
    centers: &[[f64; 3]],
    radii: &[f64],
    container: Container<'_>,
    target: Option<&Psd>,
    contact_tolerance: f64,
) -> Result<Measured, GrainpackError> {
    let t = Instant::now();
    let bad = |m: String| GrainpackError::input_data("<measure>", "particles", m);
    if centers.len() != radii.len() {
        return Err(bad(format!("{} centres but {} radii", centers.len(), radii.len())));
    }
    if let Some(r) = radii.iter().find(|r| !(r.is_finite() && **r >= 0.0)) {
        return Err(bad(format!("a radius must be finite and >= 0, got {r}")));
    }
    if radii.len() >= 2 && !radii.iter().any(|r| *r > 0.0) {
        return Err(bad("the largest radius must be positive".into()));
    }
    if !(contact_tolerance.is_finite() && contact_tolerance > -1.0) {
        return Err(bad(format!("the contact tolerance must be finite and > -1, got {contact_tolerance}")));
    }
    let domain = container.describe(dimension)?;
    let (mut m, contacts, per) = match dimension {
        2 => {
            let c: Vec<[f64; 2]> = centers.iter().map(|c| [c[0], c[1]]).collect();
            let cell = container.periodicity::<2>();
            let contacts = metrics::contacts_in(&c, radii, contact_tolerance, &cell);
            let (m, per) = common(&c, radii, &contacts, domain, target, contact_tolerance, &cell);
            (m, contacts, per)
        }
        3 => {
            let cell = container.periodicity::<3>();
            let contacts = metrics::contacts_in(centers, radii, contact_tolerance, &cell);
            let (m, per) = common(centers, radii, &contacts, domain, target, contact_tolerance, &cell);
            (m, contacts, per)
        }
        d => return Err(bad(format!("dimension {d}: particles are disks (2) or spheres (3)"))),
    };
    let s = t.elapsed().as_secs_f64();
    m.time_s = Times { total: s, metrics: s, ..Times::default() };
    Ok(Measured { metrics: m, contacts, coordination: per })
}
