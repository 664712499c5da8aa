//! The `[method]` table: which packer and its parameters.

use super::error::Problems;
use super::method_af3d::{parse_af3d, Af3dSpec, AF3D_KEYS};
use super::reader::{describe, unknown_name, Section};
use grainpack_core::dem::params::STALL_STEPS_MAX;
use grainpack_core::dem::{DemParams, Integrator, CHECK_EVERY};
use grainpack_core::pack2d::{AfParams, Densify, Ranking, Variant};
use grainpack_core::xps::params::{GRID_MIN, INSERTIONS_MIN, SWAP_TRIES_MAX};
use grainpack_core::xps::XpsParams;
use grainpack_core::CoreError;
use serde::Serialize;
use toml::Value;

/// The packer and its parameters.
#[derive(Debug, Clone, PartialEq)]
pub enum MethodSpec {
    /// 2D advancing front (seed thesis), any of its variants.
    AdvancingFront(AfParams),
    /// XProtoSphere (2D or 3D).
    XProtoSphere(XpsSpec),
    /// The advancing front in 3D (spheres).
    AdvancingFront3(Af3dSpec),
}

impl MethodSpec {
    /// The `algorithm` name in a scenario.
    pub fn algorithm(&self) -> &'static str {
        match self {
            MethodSpec::AdvancingFront(_) | MethodSpec::AdvancingFront3(_) => "advancing-front",
            MethodSpec::XProtoSphere(_) => "xprotosphere",
        }
    }

    /// The metric contact threshold, relative to `r_i + r_j`.
    pub fn contact_tolerance(&self) -> f64 {
        match self {
            MethodSpec::AdvancingFront(af) => af.contact_tolerance,
            MethodSpec::XProtoSphere(x) => x.contact_tolerance,
            MethodSpec::AdvancingFront3(a) => a.contact_tolerance,
        }
    }
}

/// The algorithm names a scenario may use.
pub const ALGORITHMS: [&str; 2] = ["advancing-front", "xprotosphere"];

const AF_KEYS: [&str; 13] = [
    "variant",
    "ols_trigger",
    "max_rejections",
    "max_queue_size",
    "boundary_min_radius",
    "densify",
    "internal_strategy",
    "outer_loop_strategy",
    "boundary_strategy",
    "ranking",
    "room_rejections",
    "wall_candidates",
    "reseed",
];
const XPS_KEYS: [&str; 10] = [
    "insertions",
    "grid",
    "cooling_k",
    "radius_tolerance",
    "overlap_tolerance",
    "oddf",
    "sdf_resolution",
    "relax",
    "inflate",
    "swap_tries",
];

/// XProtoSphere's settings: the core's parameters as the packer takes them (parsed
/// straight into [`XpsParams`] and checked by [`XpsParams::problems`]), and the two the
/// runner uses around the packer.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct XpsSpec {
    /// The packer's parameters (defaults: [`XpsParams::default`]; `relax.steps = 0` in a
    /// scenario turns the relaxation off, `None`).
    pub params: XpsParams,
    /// Cells of the signed-distance field along the longest side; `None` = the packer chooses.
    pub sdf_resolution: Option<u32>,
    /// Metric contact threshold relative to `r_i + r_j` (default 0.05), as for the
    /// advancing front.
    pub contact_tolerance: f64,
}

impl Default for XpsSpec {
    fn default() -> Self {
        XpsSpec {
            params: XpsParams::default(),
            sdf_resolution: None,
            contact_tolerance: grainpack_core::tolerance::METRIC_CONTACT_REL,
        }
    }
}

/// What the method parser needs from the rest of the scenario.
pub(crate) struct MethodContext<'a> {
    pub dimension: u8,
    pub seed_position: Option<&'a [f64]>,
}

/// Reads `[method]` (an empty table when the scenario has none). Without `algorithm`,
/// 2D scenarios use the advancing front and 3D ones XProtoSphere.
pub(crate) fn parse(mut s: Section<'_>, cx: &MethodContext<'_>, p: &mut Problems) -> Option<MethodSpec> {
    let algorithm = match s.str(p, "algorithm") {
        Some(a) => Some(a),
        None if s.table_has("algorithm") => None,
        None if cx.dimension == 2 => Some("advancing-front"),
        None => Some("xprotosphere"),
    };
    let method = match algorithm {
        Some("advancing-front") if cx.dimension == 3 => {
            for k in XPS_KEYS {
                s.hint(k, format!("`{k}` belongs to algorithm = \"xprotosphere\", not advancing-front"));
            }
            for k in AF_KEYS.into_iter().filter(|k| !AF3D_KEYS.contains(k)) {
                s.hint(
                    k,
                    format!("`{k}` is a key of the 2D advancing front; the 3D front takes {}", AF3D_KEYS.join(", ")),
                );
            }
            parse_af3d(&mut s, cx, p).map(MethodSpec::AdvancingFront3)
        }
        Some("advancing-front") => {
            s.hint("compact", "`compact` is a key of the 3D advancing front (dimension = 3)");
            s.hint("seed_at_wall", "`seed_at_wall` is a key of the 3D advancing front (dimension = 3)");
            for k in XPS_KEYS {
                s.hint(k, format!("`{k}` belongs to algorithm = \"xprotosphere\", not advancing-front"));
            }
            parse_af(&mut s, cx, p).map(MethodSpec::AdvancingFront)
        }
        Some("xprotosphere") => {
            for k in AF_KEYS {
                s.hint(k, format!("`{k}` belongs to algorithm = \"advancing-front\", not xprotosphere"));
            }
            parse_xps(&mut s, p).map(MethodSpec::XProtoSphere)
        }
        Some(other) => {
            p.push(s.key("algorithm"), unknown_name("algorithm", other, &ALGORITHMS));
            // the other keys cannot be judged without the algorithm; only report strangers
            for k in AF_KEYS.iter().chain(&XPS_KEYS).chain(&AF3D_KEYS).chain(&["contact_tolerance"]) {
                s.allow(k);
            }
            None
        }
        None => None,
    };
    s.finish(p);
    method
}

fn parse_af(s: &mut Section<'_>, cx: &MethodContext<'_>, p: &mut Problems) -> Option<AfParams> {
    let before = p.len();
    let variant = match s.str(p, "variant") {
        None => Variant::AFMesh,
        Some(name) => Variant::from_name(name).unwrap_or_else(|| {
            p.push(s.key("variant"), unknown_name("advancing-front variant", name, &Variant::NAMES));
            Variant::AFMesh
        }),
    };
    let mut af = AfParams::for_variant(variant);

    parse_ols_trigger(s, p, &mut af);

    if let Some(n) = s.int(p, "max_rejections", 0, u32::MAX as i64) {
        af.max_rejections = n as u32;
    }
    let room = s.int(p, "room_rejections", 0, u32::MAX as i64);
    if let Some(name) = s.str(p, "ranking") {
        match Ranking::from_name(name) {
            Some(r) => af.ranking = r,
            None => p.push(s.key("ranking"), unknown_name("ranking", name, &Ranking::NAMES)),
        }
    }
    if let Some(n) = s.int(p, "max_queue_size", 1, u32::MAX as i64) {
        af.max_queue_size = n as usize;
    }
    if let Some(r) = positive(s, p, "boundary_min_radius") {
        af.boundary_min_radius = Some(r);
    }
    parse_densify(s, p, &mut af);
    // the thesis densifies a plain pack (section 6.9.0.3): without an explicit
    // room_rejections, densification starts from Algorithm 3's front removal
    match room {
        Some(n) => af.room_rejections = n as u32,
        None if af.densify.is_some() => af.room_rejections = 0,
        None => {}
    }
    if let Some(x) = fraction(s, p, "contact_tolerance", false) {
        af.contact_tolerance = x;
    }
    for (key, field) in [
        ("internal_strategy", &mut af.internal_strategy),
        ("outer_loop_strategy", &mut af.outer_loop_strategy),
        ("boundary_strategy", &mut af.boundary_strategy),
        ("wall_candidates", &mut af.wall_candidates),
        ("reseed", &mut af.reseed),
    ] {
        if let Some(b) = s.bool(p, key) {
            *field = b;
        }
    }
    if let Some(sp) = cx.seed_position {
        if sp.len() == 2 {
            af.seed_position = Some(glam::DVec2::new(sp[0], sp[1]));
        }
    }
    (p.len() == before).then_some(af)
}

/// `ols_trigger = { porosity = x | false, sides = n | false }` into `af`.
fn parse_ols_trigger(s: &mut Section<'_>, p: &mut Problems, af: &mut AfParams) {
    if let Some(mut t) = s.table(p, "ols_trigger") {
        let porosity = trigger_value(&mut t, p, "porosity", |p, key, v| {
            let x = super::reader::as_f64(p, key, v)?;
            if (0.0..=1.0).contains(&x) {
                Some(x)
            } else {
                p.push(key, format!("a porosity lies in [0, 1], found {x}"));
                None
            }
        });
        let sides = trigger_value(&mut t, p, "sides", |p, key, v| {
            super::reader::as_int(p, key, v, 3, u32::MAX as i64).map(|n| n as u32)
        });
        t.finish(p);
        if let (Ok(po), Ok(si)) = (porosity, sides) {
            if let Some(po) = po {
                af.ols_trigger.porosity = po;
            }
            if let Some(si) = si {
                af.ols_trigger.sides = si;
            }
            if af.ols_trigger.porosity.is_none() && af.ols_trigger.sides.is_none() {
                p.push(
                    s.key("ols_trigger"),
                    "both conditions are off, so OLS would never relocate; \
                     to switch OLS off write outer_loop_strategy = false",
                );
            }
        }
    }
}

/// `densify = true | false | { holes = true, boundary_min_radius = r }` into `af`.
fn parse_densify(s: &mut Section<'_>, p: &mut Problems, af: &mut AfParams) {
    match s.value("densify") {
        None => {}
        Some(Value::Boolean(true)) => af.densify = Some(Densify { holes: true, boundary_min_radius: None }),
        Some(Value::Boolean(false)) => af.densify = None,
        Some(Value::Table(t)) => {
            let mut d = Section::new(s.key("densify"), t);
            let holes = d.bool(p, "holes").unwrap_or(true);
            let bmr = positive(&mut d, p, "boundary_min_radius");
            d.finish(p);
            af.densify = Some(Densify { holes, boundary_min_radius: bmr });
        }
        Some(other) => {
            p.push(
                s.key("densify"),
                format!(
                    "expected a table {{ holes = true, boundary_min_radius = r }} or a boolean, found {}",
                    describe(other)
                ),
            );
        }
    }
}

/// One condition of `ols_trigger`: `Ok(None)` when absent (keep the default),
/// `Ok(Some(None))` for `false` (condition off), `Ok(Some(Some(x)))` for a value, and
/// `Err(())` when the value is unusable (a problem has been recorded).
type Trigger<T> = Result<Option<Option<T>>, ()>;

fn trigger_value<T>(
    t: &mut Section<'_>,
    p: &mut Problems,
    key: &'static str,
    read: impl FnOnce(&mut Problems, &str, &Value) -> Option<T>,
) -> Trigger<T> {
    let full = t.key(key);
    match t.value(key) {
        None => Ok(None),
        Some(Value::Boolean(false)) => Ok(Some(None)),
        Some(Value::Boolean(true)) => {
            p.push(full, "true is not a threshold; give a value, or false to turn this condition off");
            Err(())
        }
        Some(v) => read(p, &full, v).map(|x| Some(Some(x))).ok_or(()),
    }
}

fn positive(s: &mut Section<'_>, p: &mut Problems, key: &'static str) -> Option<f64> {
    let x = s.f64(p, key)?;
    if x <= 0.0 {
        p.push(s.key(key), format!("must be positive, found {x}"));
        return None;
    }
    Some(x)
}

/// A number in `(0, 1]` (or `[0, 1]` with `zero_ok`).
pub(super) fn fraction(s: &mut Section<'_>, p: &mut Problems, key: &'static str, zero_ok: bool) -> Option<f64> {
    let x = s.f64(p, key)?;
    let ok = if zero_ok { (0.0..=1.0).contains(&x) } else { x > 0.0 && x <= 1.0 };
    if !ok {
        let range = if zero_ok { "[0, 1]" } else { "(0, 1]" };
        p.push(s.key(key), format!("must lie in {range}, found {x}"));
        return None;
    }
    Some(x)
}

/// Reads the XProtoSphere keys into core's parameters: the reader checks each value's
/// type, [`XpsParams::problems`] its range (one message per key).
fn parse_xps(s: &mut Section<'_>, p: &mut Problems) -> Option<XpsSpec> {
    let mut x = XpsSpec::default();
    let before = p.len();
    let m = &mut x.params;
    let mut dem = m.relax.unwrap_or_default();
    read_u32(s, p, "insertions", (INSERTIONS_MIN, u32::MAX), &mut m.insertions);
    read_u32(s, p, "grid", (GRID_MIN, u32::MAX), &mut m.grid);
    read_f64(s, p, "cooling_k", &mut m.cooling_k);
    read_f64(s, p, "radius_tolerance", &mut m.radius_tolerance);
    read_f64(s, p, "overlap_tolerance", &mut m.overlap_tolerance);
    read_f64(s, p, "inflate", &mut m.inflate);
    read_u32(s, p, "swap_tries", (0, SWAP_TRIES_MAX), &mut m.swap_tries);
    if let Some(mut o) = s.table(p, "oddf") {
        read_f64(&mut o, p, "min", &mut m.oddf.0);
        read_f64(&mut o, p, "max", &mut m.oddf.1);
        o.finish(p);
    }
    if let Some(mut r) = s.table(p, "relax") {
        parse_relax(&mut r, p, &mut dem, &mut m.local_reach);
        r.finish(p);
    }
    if let Some(v) = fraction(s, p, "contact_tolerance", false) {
        x.contact_tolerance = v;
    }
    if let Some(n) = s.int(p, "sdf_resolution", 2, u32::MAX as i64) {
        x.sdf_resolution = Some(n as u32);
    }
    // the relaxation's keys are checked even where `steps = 0` turns it off
    x.params.relax = Some(dem);
    for e in x.params.problems() {
        match e {
            CoreError::InvalidParameter { key, message } => p.push(key, message),
            other => p.push(s.key("algorithm"), other.to_string()),
        }
    }
    if dem.steps == 0 {
        x.params.relax = None;
    }
    (p.len() == before).then_some(x)
}

/// The `[method.relax]` table into `dem` (and `local_reach`, which the rounds use).
pub(super) fn parse_relax(r: &mut Section<'_>, p: &mut Problems, dem: &mut DemParams, local_reach: &mut f64) {
    read_u32(r, p, "steps", (0, u32::MAX), &mut dem.steps);
    read_f64(r, p, "stiffness", &mut dem.stiffness);
    read_f64(r, p, "damping", &mut dem.damping);
    read_f64(r, p, "restitution", &mut dem.restitution);
    if let Some(name) = r.str(p, "integrator") {
        match name {
            "fire" => dem.integrator = Integrator::Fire,
            "paper" => dem.integrator = Integrator::Paper,
            other => p.push(r.key("integrator"), unknown_name("relaxation integrator", other, &["fire", "paper"])),
        }
    }
    read_f64(r, p, "dt_max", &mut dem.fire_dt_max);
    read_u32(r, p, "stall_steps", (CHECK_EVERY, STALL_STEPS_MAX), &mut dem.stall_steps);
    read_f64(r, p, "local_reach", local_reach);
}

/// A number into `to` when `key` holds one (its range is the core's to check).
fn read_f64(s: &mut Section<'_>, p: &mut Problems, key: &'static str, to: &mut f64) {
    if let Some(v) = s.f64(p, key) {
        *to = v;
    }
}

/// An integer within `(min, max)` (the core's bounds) into `to` when `key` holds one.
fn read_u32(s: &mut Section<'_>, p: &mut Problems, key: &'static str, (min, max): (u32, u32), to: &mut u32) {
    if let Some(n) = s.int(p, key, min as i64, max as i64) {
        *to = n as u32;
    }
}
