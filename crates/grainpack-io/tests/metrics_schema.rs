//! `docs/metrics.md` and the [`Metrics`] record agree.
//!
//! The rule, on key paths (object keys joined with `.`; arrays and the `scenario` table are
//! leaves; the side counts under `polygons` read as `polygons.<sides>`):
//!
//! 1. the keys that CAN appear are those of complete records: every optional section and
//!    field present (once per kind of `sdf`), plus `scenario`, which `write_outputs` adds;
//! 2. the keys documented (the first column of the tables of `docs/metrics.md`, in
//!    backticks) must be exactly those: no key without its line, no line for a key that
//!    can never appear;
//! 3. real runs (a 2D advancing front and a 3D and a 2D XProtoSphere box) and
//!    [`measure`] write only documented keys, and every key every method has.

use grainpack_core::domain3::{MeshReport, SdfBuildStats};
use grainpack_core::metrics::OverlapStats;
use grainpack_core::psd::{Basis, PsdFidelity};
use grainpack_core::xps::XpsStats;
use grainpack_io::metrics::methods::DensifyMetrics;
use grainpack_io::metrics::*;
use grainpack_io::run::run_scenario;
use grainpack_io::scenario::parse_scenario;
use serde_json::Value;
use std::collections::BTreeSet;
use std::path::Path;

/// The key paths of a `metrics.json` value.
fn paths(v: &Value, prefix: &str, out: &mut BTreeSet<String>) {
    match v {
        Value::Object(m) if prefix != "scenario" => {
            for (k, x) in m {
                let k = if prefix == "polygons" || prefix == "tiles.polygons" { "<sides>" } else { k.as_str() };
                let p = if prefix.is_empty() { k.to_string() } else { format!("{prefix}.{k}") };
                paths(x, &p, out);
            }
        }
        _ => {
            out.insert(prefix.to_string());
        }
    }
}

fn keys(m: &Metrics) -> BTreeSet<String> {
    let mut out = BTreeSet::new();
    paths(&m.to_json(), "", &mut out);
    out
}

/// A record with every optional section and field present (no `..Default` on the types
/// with options, so that a new field has to be added here).
fn complete(sdf: SdfMetrics) -> Metrics {
    let psd = PsdFidelity {
        basis: Basis::Number,
        bins: 1,
        chi2: 0.0,
        chi2_over_noise: Some(0.0),
        bhattacharyya: Some(0.0),
        jensen_shannon: Some(0.0),
        kullback_leibler: Some(0.0),
        max_abs_fraction_error: Some(0.0),
        max_offset_from_values: Some(0.0),
        ks_number: Some(0.0),
        mean_measure_ratio: 1.0,
        outside_range: 0,
    };
    let mut af = AdvancingFrontMetrics { densify: Some(DensifyMetrics::default()), ..Default::default() };
    af.polygons.insert("3".into(), 1);
    Metrics {
        name: Some("n".into()),
        grainpack_version: "v".into(),
        dimension: 2,
        seed: Some(1),
        algorithm: Some("a".into()),
        variant: Some("v".into()),
        partial: false,
        n: 0,
        domain: DomainMetrics {
            kind: "box".into(),
            area: Some(1.0),
            volume: Some(1.0),
            components: Some(ComponentMetrics::default()),
            voxels: Some(VoxelMetrics::default()),
        },
        density: 0.0,
        porosity: 1.0,
        coordination: 0.0,
        contact_threshold: 0.05,
        contacts: 0,
        fabric_eigenvalues: vec![],
        contact_angles: Some(ContactAngles::default()),
        overlap: OverlapStats::default(),
        containment_worst_rel: Some(0.0),
        psd: Some(psd),
        radius: RadiusSummary::default(),
        advancing_front: Some(af),
        distance_field: Some(DistanceFieldMetrics::default()),
        xprotosphere: Some(XpsStats::default()),
        front3d: Some(grainpack_core::pack3d::Af3dStats::default()),
        compaction: Some(grainpack_core::compact::CompactStats::default()),
        target: Some(TargetMetrics { shake: Some(ShakeMetrics::default()), ..Default::default() }),
        tiles: Some(TilesMetrics {
            polygons: [(3, 1)].into_iter().collect(),
            workers: Some(1),
            peak_process_bytes: Some(0),
            ..Default::default()
        }),
        mesh: Some(MeshReport::default()),
        sdf: Some(sdf),
        time_s: Times {
            total: 0.0,
            setup: Some(0.0),
            packing: Some(0.0),
            metrics: 0.0,
            advancing_front: Some(AdvancingFrontTimes::default()),
            xprotosphere: Some(XpsTimes::default()),
        },
    }
}

fn possible() -> BTreeSet<String> {
    let mut all = keys(&complete(SdfMetrics::Mesh(SdfBuildStats::default())));
    all.extend(keys(&complete(SdfMetrics::Grid { cells: 1, cell: 1.0 })));
    all.insert("scenario".into());
    all
}

/// The keys `docs/metrics.md` documents: the backticked first cell of each table row.
fn documented() -> BTreeSet<String> {
    let doc = std::fs::read_to_string(Path::new(env!("CARGO_MANIFEST_DIR")).join("../../docs/metrics.md"))
        .expect("docs/metrics.md");
    doc.lines()
        .filter_map(|l| l.strip_prefix("| `"))
        .filter_map(|l| l.split_once('`'))
        .map(|(k, _)| k.to_string())
        .collect()
}

#[test]
fn documented_keys_are_the_possible_keys() {
    let (doc, can) = (documented(), possible());
    let undocumented: Vec<_> = can.difference(&doc).collect();
    let impossible: Vec<_> = doc.difference(&can).collect();
    assert!(undocumented.is_empty(), "keys of metrics.json missing from docs/metrics.md: {undocumented:?}");
    assert!(impossible.is_empty(), "keys in docs/metrics.md that metrics.json never has: {impossible:?}");
}

const AF_BOX: &str = r#"
name = "schema-af"
[domain]
type = "box"
min = [0.0, 0.0]
max = [8.0, 8.0]
[radii]
type = "uniform"
min = 0.2
max = 0.4
"#;

/// AF_BOX to a target porosity (the `target` section), briefly shaken.
const AF_BOX_TARGET: &str = "[target]\nporosity = 0.3\nshake = 20\n";

const XPS_BOX_3D: &str = r#"
name = "schema-xps"
dimension = 3
[domain]
type = "box"
min = [0.0, 0.0, 0.0]
max = [2.0, 2.0, 2.0]
[radii]
type = "uniform"
min = 0.2
max = 0.3
[method]
algorithm = "xprotosphere"
insertions = 2
relax = { steps = 20 }
"#;

const XPS_BOX_2D: &str = r#"
name = "schema-xps-2d"
[domain]
type = "box"
min = [0.0, 0.0]
max = [4.0, 4.0]
[radii]
type = "uniform"
min = 0.2
max = 0.3
[method]
algorithm = "xprotosphere"
insertions = 2
relax = { steps = 20 }
"#;

/// The keys every record has, whatever the method.
const SHARED: [&str; 13] = [
    "n",
    "dimension",
    "density",
    "porosity",
    "coordination",
    "contacts",
    "contact_threshold",
    "fabric_eigenvalues",
    "overlap.max_rel",
    "overlap.mean_rel",
    "radius.mean",
    "time_s.total",
    "time_s.metrics",
];

#[test]
fn runs_write_documented_keys_and_share_them() {
    let doc = documented();
    let mut seen = Vec::new();
    let target = format!("{}{AF_BOX_TARGET}", AF_BOX.replace("schema-af", "schema-af-target"));
    for text in [AF_BOX, XPS_BOX_3D, XPS_BOX_2D, target.as_str()] {
        let sc = parse_scenario(text, None, Path::new("."), &[]).unwrap();
        let out = run_scenario(&sc, &grainpack_core::progress::NoProgress).unwrap();
        let k = keys(&out.metrics);
        let extra: Vec<_> = k.difference(&doc).collect();
        assert!(extra.is_empty(), "{}: undocumented keys {extra:?}", sc.name);
        seen.push(k);
    }
    let m = measure(3, &[[0.0; 3], [2.0, 0.0, 0.0]], &[1.0, 1.0], Container::Measure(27.0), None, 0.05).unwrap();
    let k = keys(&m);
    assert!(k.is_subset(&doc), "{:?}", k.difference(&doc).collect::<Vec<_>>());
    seen.push(k);
    for k in SHARED {
        assert!(seen.iter().all(|s| s.contains(k)), "{k} missing from a record");
    }
    // the same keys in 2D and 3D wherever the quantity exists in both: the 3D and 2D
    // XProtoSphere runs differ only by the 2D contact angles and area / volume
    let diff: BTreeSet<_> = seen[1].symmetric_difference(&seen[2]).cloned().collect();
    let want: BTreeSet<String> = [
        "contact_angles.bin_width_deg",
        "contact_angles.counts",
        "domain.area",
        "domain.volume",
        "sdf.cell",
        "sdf.cells",
    ]
    .map(String::from)
    .into();
    assert_eq!(diff, want);
}
