//! The `[method]` table: which packer and its parameters.

use super::error::Problems;
use super::reader::{describe, unknown_name, Section};
use grainpack_core::dem::Integrator;
use grainpack_core::pack2d::{AfParams, Densify, Ranking, Variant};
use serde::Serialize;
use toml::Value;

/// The packer and its parameters.
#[derive(Debug, Clone, PartialEq)]
pub enum MethodSpec {
    /// 2D advancing front (seed thesis), any of its variants.
    AdvancingFront(AfParams),
    /// XProtoSphere (2D or 3D).
    XProtoSphere(XpsSpec),
}

impl MethodSpec {
    /// The `algorithm` name in a scenario.
    pub fn algorithm(&self) -> &'static str {
        match self {
            MethodSpec::AdvancingFront(_) => "advancing-front",
            MethodSpec::XProtoSphere(_) => "xprotosphere",
        }
    }

    /// The metric contact threshold, relative to `r_i + r_j`.
    pub fn contact_tolerance(&self) -> f64 {
        match self {
            MethodSpec::AdvancingFront(af) => af.contact_tolerance,
            MethodSpec::XProtoSphere(x) => x.contact_tolerance,
        }
    }
}

/// The algorithm names a scenario may use.
pub const ALGORITHMS: [&str; 2] = ["advancing-front", "xprotosphere"];

const AF_KEYS: [&str; 12] = [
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

/// XProtoSphere parameters (seed paper, Algorithms 2 and 3); every field has the paper's
/// default, see [`XpsSpec::default`].
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct XpsSpec {
    /// Most insertion rounds, Algorithm 3's "maximum insertion number" (default 200).
    pub insertions: u32,
    /// Prototype grid cells along the domain's longest side; `None` (default): the finer of
    /// 64 cells and cells of two mean radii (see `grainpack_core::xps::PROTOTYPE_CELL_AUTO_REL`).
    pub grid: Option<u32>,
    /// Cooling constant of the radius schedule (default 0.01).
    pub cooling_k: f64,
    /// Relative tolerance on a prototype's radius against its target (default 0.01).
    pub radius_tolerance: f64,
    /// `ξ` of the paper's section 4.3: overlap a new sphere may have with the others when
    /// relaxation is on, relative to its own (the smaller) radius (default 0.5).
    pub overlap_tolerance: f64,
    /// Range of `ρ` of the randomly offset distance field (ODDF, Eq. 6) of the first round.
    pub oddf: Oddf,
    /// Cells of the signed-distance field along the longest side; `None` = the packer chooses.
    pub sdf_resolution: Option<u32>,
    /// The final relaxation.
    pub relax: RelaxSpec,
    /// Compression by inflation (grainpack's addition): the rounds insert radii divided
    /// by this factor and the relaxation grows them back once the rounds stall; 1 = the
    /// paper's protocol (default `grainpack_core::xps::INFLATE_DEFAULT`, 1; used only
    /// with relaxation).
    pub inflate: f64,
    /// Radius swaps while inflating (grainpack's addition): random smaller partners each
    /// compressed sphere tries (`grainpack_core::xps::swap`); 0 = off (default).
    pub swap_tries: u32,
    /// Metric contact threshold relative to `r_i + r_j` (default 0.05), as for the
    /// advancing front.
    pub contact_tolerance: f64,
}

/// Range of the random offset `ρ` of the offset distance field, Eq. 6 (defaults 0.04 and 0.2).
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Oddf {
    pub min: f64,
    pub max: f64,
}

/// The discrete-element relaxation after each round (Algorithm 2, Eqs. 7-9).
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct RelaxSpec {
    /// Most steps per relaxation (default 1000; 0 = no relaxation).
    pub steps: u32,
    /// `Y` of the contact stiffness `k_i = Y r_i^(D-2)`; `None` = 1 (with masses `r^D` only
    /// the time scale depends on it).
    pub stiffness: Option<f64>,
    /// `λ` of the sign-based damping of Eq. 8, in [0, 1) (default 0.2).
    pub damping: f64,
    /// Restitution `e` of the wall correction of Eq. 9, in [0, 1] (default 0.5).
    pub restitution: f64,
    /// `"fire"` (default: FIRE minimisation with the same forces and walls) or `"paper"`
    /// (Eq. 8's sign-based damping at a fixed step).
    pub integrator: Integrator,
    /// FIRE's largest time step relative to the stable step of the plain integrator
    /// (default `grainpack_core::dem::fire::DT_MAX_REL`, 2.5).
    pub dt_max: f64,
    /// The rounds' relaxations (and the inflation stages', with `inflate` above 1) stop once
    /// their largest overlap has not fallen by 2% over this many steps (default `grainpack_core::dem::STALL_STEPS`, 200): fewer save time
    /// for a little density (BENCHMARKS.md).
    pub stall_steps: u32,
    /// Relax the rounds near jamming locally: the spheres within this many largest radii
    /// of a round's new ones move, the others are held (default 0: off; faster, less dense).
    pub local_reach: f64,
}

impl Default for XpsSpec {
    fn default() -> Self {
        XpsSpec {
            insertions: 200,
            grid: None,
            cooling_k: 0.01,
            radius_tolerance: 0.01,
            overlap_tolerance: 0.5,
            oddf: Oddf { min: 0.04, max: 0.2 },
            sdf_resolution: None,
            relax: RelaxSpec {
                steps: 1000,
                stiffness: None,
                damping: 0.2,
                restitution: 0.5,
                integrator: Integrator::Fire,
                dt_max: grainpack_core::dem::fire::DT_MAX_REL,
                stall_steps: grainpack_core::dem::STALL_STEPS,
                local_reach: 0.0,
            },
            inflate: grainpack_core::xps::INFLATE_DEFAULT,
            swap_tries: grainpack_core::xps::swap::SWAP_TRIES,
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
        Some("advancing-front") => {
            if cx.dimension != 2 {
                p.push(
                    s.key("algorithm"),
                    format!(
                        "advancing-front packs disks (2D) only for now, but dimension = {}; \
                         use algorithm = \"xprotosphere\" for spheres",
                        cx.dimension
                    ),
                );
            }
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
            for k in AF_KEYS.iter().chain(&XPS_KEYS).chain(&["contact_tolerance"]) {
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

/// Largest `relax.dt_max` a scenario may ask for (FIRE restarts whenever the step
/// overshoots, so a larger one only wastes steps).
const DT_MAX_LIMIT: f64 = 20.0;
/// Largest `relax.stall_steps` (past the default `steps` budget of 1000 by far: the stall
/// stop is then off in all but name).
const STALL_STEPS_LIMIT: i64 = 1_000_000;
/// Largest `relax.local_reach` (in largest radii: past it the region is the whole packing).
const LOCAL_REACH_LIMIT: f64 = 1000.0;

fn positive(s: &mut Section<'_>, p: &mut Problems, key: &'static str) -> Option<f64> {
    let x = s.f64(p, key)?;
    if x <= 0.0 {
        p.push(s.key(key), format!("must be positive, found {x}"));
        return None;
    }
    Some(x)
}

/// A number in `(0, 1]` (or `[0, 1]` with `zero_ok`).
fn fraction(s: &mut Section<'_>, p: &mut Problems, key: &'static str, zero_ok: bool) -> Option<f64> {
    let x = s.f64(p, key)?;
    let ok = if zero_ok { (0.0..=1.0).contains(&x) } else { x > 0.0 && x <= 1.0 };
    if !ok {
        let range = if zero_ok { "[0, 1]" } else { "(0, 1]" };
        p.push(s.key(key), format!("must lie in {range}, found {x}"));
        return None;
    }
    Some(x)
}

fn parse_xps(s: &mut Section<'_>, p: &mut Problems) -> Option<XpsSpec> {
    let mut x = XpsSpec::default();
    let before = p.len();
    if let Some(n) = s.int(p, "insertions", 1, u32::MAX as i64) {
        x.insertions = n as u32;
    }
    if let Some(n) = s.int(p, "grid", 2, u32::MAX as i64) {
        x.grid = Some(n as u32);
    }
    if let Some(v) = positive(s, p, "cooling_k") {
        x.cooling_k = v;
    }
    if let Some(v) = s.f64(p, "radius_tolerance") {
        if v > 0.0 && v < 1.0 {
            x.radius_tolerance = v;
        } else {
            p.push(s.key("radius_tolerance"), format!("must lie in (0, 1), found {v}"));
        }
    }
    if let Some(v) = fraction(s, p, "overlap_tolerance", false) {
        x.overlap_tolerance = v;
    }
    if let Some(v) = fraction(s, p, "contact_tolerance", false) {
        x.contact_tolerance = v;
    }
    if let Some(n) = s.int(p, "sdf_resolution", 2, u32::MAX as i64) {
        x.sdf_resolution = Some(n as u32);
    }
    if let Some(v) = s.f64(p, "inflate") {
        let max = grainpack_core::xps::INFLATE_MAX;
        if (1.0..=max).contains(&v) {
            x.inflate = v;
        } else {
            p.push(s.key("inflate"), format!("must lie in [1, {max}] (a radius factor; 1 = off), found {v}"));
        }
    }
    if let Some(n) = s.int(p, "swap_tries", 0, 1024) {
        x.swap_tries = n as u32;
    }
    if let Some(mut o) = s.table(p, "oddf") {
        if let Some(v) = fraction(&mut o, p, "min", true) {
            x.oddf.min = v;
        }
        if let Some(v) = fraction(&mut o, p, "max", true) {
            x.oddf.max = v;
        }
        if x.oddf.min >= x.oddf.max {
            p.push(o.key("min"), format!("min must be below max, found min = {} >= max = {}", x.oddf.min, x.oddf.max));
        }
        o.finish(p);
    }
    if let Some(mut r) = s.table(p, "relax") {
        if let Some(n) = r.int(p, "steps", 0, u32::MAX as i64) {
            x.relax.steps = n as u32;
        }
        if let Some(v) = positive(&mut r, p, "stiffness") {
            x.relax.stiffness = Some(v);
        }
        if let Some(v) = fraction(&mut r, p, "damping", true) {
            x.relax.damping = v;
        }
        if let Some(v) = fraction(&mut r, p, "restitution", true) {
            x.relax.restitution = v;
        }
        if let Some(name) = r.str(p, "integrator") {
            match name {
                "fire" => x.relax.integrator = Integrator::Fire,
                "paper" => x.relax.integrator = Integrator::Paper,
                other => p.push(r.key("integrator"), unknown_name("relaxation integrator", other, &["fire", "paper"])),
            }
        }
        if let Some(v) = r.f64(p, "dt_max") {
            let (lo, hi) = (grainpack_core::dem::fire::DT_MIN_REL, DT_MAX_LIMIT);
            if (lo..=hi).contains(&v) {
                x.relax.dt_max = v;
            } else {
                p.push(
                    r.key("dt_max"),
                    format!("must lie in [{lo}, {hi}] (FIRE's largest step over the stable step), found {v}"),
                );
            }
        }
        if let Some(n) = r.int(p, "stall_steps", grainpack_core::dem::CHECK_EVERY as i64, STALL_STEPS_LIMIT) {
            x.relax.stall_steps = n as u32;
        }
        if let Some(v) = r.f64(p, "local_reach") {
            if (0.0..=LOCAL_REACH_LIMIT).contains(&v) {
                x.relax.local_reach = v;
            } else {
                p.push(
                    r.key("local_reach"),
                    format!("must lie in [0, {LOCAL_REACH_LIMIT}] (largest radii; 0 = off), found {v}"),
                );
            }
        }
        r.finish(p);
    }
    (p.len() == before).then_some(x)
}
