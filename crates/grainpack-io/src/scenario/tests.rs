//! Scenario parsing: the shared acceptance scenarios, malformed inputs, overrides.

use super::*;
use grainpack_core::pack2d::Variant;
use grainpack_core::psd::{Basis, RadiusDistribution};
use std::fs;

const DOMAIN: &str = "[domain]\ntype = \"box\"\nmin = [0.0, 0.0]\nmax = [10.0, 10.0]\n";
const RADII: &str = "[radii]\ntype = \"uniform\"\nmin = 0.1\nmax = 0.2\n";
const METHOD: &str = "[method]\nalgorithm = \"advancing-front\"\n";

fn shared_scenarios() -> Option<PathBuf> {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../../shared/scenarios");
    if dir.is_dir() {
        Some(dir)
    } else {
        println!("note: {} is absent; skipping the shared scenarios", dir.display());
        None
    }
}

fn af(sc: &Scenario) -> &grainpack_core::pack2d::AfParams {
    match &sc.method {
        MethodSpec::AdvancingFront(a) => a,
        other => panic!("expected advancing-front, got {other:?}"),
    }
}

fn xps(sc: &Scenario) -> &XpsSpec {
    match &sc.method {
        MethodSpec::XProtoSphere(x) => x,
        other => panic!("expected xprotosphere, got {other:?}"),
    }
}

#[test]
fn every_shared_scenario_parses() {
    let Some(dir) = shared_scenarios() else { return };
    let mut files: Vec<PathBuf> = fs::read_dir(&dir)
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| p.extension().is_some_and(|e| e == "toml"))
        .collect();
    files.sort();
    assert!(!files.is_empty(), "no scenarios in {}", dir.display());
    for f in &files {
        let sc = load_scenario(f, &[]).unwrap_or_else(|e| panic!("{} must parse:\n{e}", f.display()));
        assert_eq!(sc.name, f.file_stem().unwrap().to_string_lossy(), "names match file stems");
        assert_eq!(sc.domain.spec.dimension(), sc.dimension);
        assert_eq!(sc.output.formats, vec![Format::Csv, Format::Json]);
    }
}

#[test]
fn shared_scenarios_carry_their_values() {
    let Some(dir) = shared_scenarios() else { return };
    let load = |n: &str| load_scenario(&dir.join(n), &[]).unwrap();

    let bagi = load("bagi2005.toml");
    let a = af(&bagi);
    assert_eq!(a.variant, Variant::AFMeshOLSIS);
    assert!(
        a.internal_strategy
            && a.outer_loop_strategy
            && !a.boundary_strategy
            && a.ranking == grainpack_core::pack2d::Ranking::Mesh
    );
    assert_eq!((a.ols_trigger.porosity, a.ols_trigger.sides), (Some(0.222), Some(5)));
    assert_eq!((a.max_rejections, a.max_queue_size), (6, 10));
    assert_eq!(bagi.radii.distribution, RadiusDistribution::Uniform { min: 0.06, max: 0.42 });
    assert_eq!(bagi.radii.basis, Basis::Number);
    assert_eq!(bagi.domain.spec, DomainSpec::Box { min: vec![0.0, 0.0], max: vec![100.0, 100.0] });
    let reference = bagi.reference.as_ref().unwrap();
    assert_eq!(reference["particles"].as_integer(), Some(40243));

    let dens = load("bagi2005-densify.toml");
    assert_eq!(
        af(&dens).densify,
        Some(grainpack_core::pack2d::Densify { holes: true, boundary_min_radius: Some(0.065) })
    );

    let mono = load("mono-circle.toml");
    assert_eq!(mono.domain.spec, DomainSpec::Circle { center: [0.0, 0.0], radius: 10.0 });
    assert_eq!(af(&mono).boundary_min_radius, Some(0.15));
    assert!(af(&mono).boundary_strategy);

    let ben = load("benabbou2008.toml");
    match &ben.radii.distribution {
        RadiusDistribution::Histogram { edges, weights } => assert_eq!((edges.len(), weights.len()), (13, 12)),
        other => panic!("{other:?}"),
    }

    let holes = load("af-holes-2d.toml");
    match &holes.domain.spec {
        DomainSpec::Polygon { source: PolygonSource::Rings(r), scale } => {
            assert_eq!(r.len(), 3);
            assert_eq!(r[2].len(), 3);
            assert_eq!(*scale, 1.0);
        }
        other => panic!("{other:?}"),
    }
    assert_eq!(holes.domain.seed_position, Some(vec![5.0, 5.0]));
    assert_eq!(af(&holes).seed_position, Some(glam::DVec2::new(5.0, 5.0)));

    let berea = load("af-berea-slice.toml");
    match &berea.domain.spec {
        DomainSpec::Image { file, solid, pixel_size, raw } => {
            assert!(file.is_file(), "resolved against the scenario's folder: {}", file.display());
            assert_eq!((*solid, *pixel_size, *raw), (Solid::White, 1.0, None));
        }
        other => panic!("{other:?}"),
    }

    let bunny = load("xps-bunny-A.toml");
    assert_eq!(bunny.dimension, 3);
    match &bunny.domain.spec {
        DomainSpec::Mesh { file, fit, scale, allow_open, .. } => {
            assert!(file.ends_with("bunny_xprotosphere.obj") && file.is_file());
            assert_eq!((*fit, *scale, *allow_open), (Some(1.0), None, None));
        }
        other => panic!("{other:?}"),
    }
    let x = xps(&bunny);
    assert_eq!(x.params.overlap_tolerance, 0.6);
    assert_eq!(x.params.relax.map(|r| r.steps), Some(1000));
    assert_eq!((x.params.insertions, x.params.grid, x.params.oddf), (200, 0, (0.04, 0.2)));

    let bunny2d = load("xps-bunny-2d.toml");
    assert_eq!(bunny2d.dimension, 2);
    assert!(
        matches!(bunny2d.domain.spec, DomainSpec::Polygon { source: PolygonSource::File(_), scale } if scale == 100.0)
    );
}

/// A scenario folder with the files the malformed cases refer to.
fn fixture_dir() -> tempfile::TempDir {
    let dir = tempfile::tempdir().unwrap();
    fs::write(dir.path().join("slice.png"), b"not really a png, only its presence is checked").unwrap();
    fs::write(dir.path().join("slice.raw"), vec![0u8; 12]).unwrap();
    fs::write(dir.path().join("shape.obj"), "v 0 0 0\n").unwrap();
    fs::write(dir.path().join("shape.geojson"), "{}").unwrap();
    dir
}

#[test]
fn malformed_scenarios_name_file_key_and_problem() {
    let d2 = |domain: &str| format!("{domain}\n{RADII}\n{METHOD}");
    let r2 = |radii: &str| format!("{DOMAIN}\n{radii}\n{METHOD}");
    let m2 = |method: &str| format!("{DOMAIN}\n{RADII}\n{method}");
    let xps_method = "[method]\nalgorithm = \"xprotosphere\"\n";
    let m3 = |extra: &str| {
        format!("dimension = 3\n[domain]\ntype = \"sphere\"\ncenter = [0, 0, 0]\nradius = 1.0\n{RADII}\n{xps_method}{extra}")
    };
    let none: &[&str] = &[];
    // (scenario text, overrides, expected key, expected fragment of the message)
    let cases: Vec<(String, &[&str], &str, &str)> = vec![
        (format!("dimenson = 2\n{}", d2(DOMAIN)), none, "dimenson", "unknown key; did you mean `dimension`?"),
        (
            d2("[domain]\ntype = \"circle\"\ncenter = [0, 0]\nradius = 1.0\nradious = 2.0"),
            none,
            "domain.radious",
            "did you mean `radius`?",
        ),
        (format!("seed = \"one\"\n{}", d2(DOMAIN)), none, "seed", "expected a non-negative integer, found a string (\"one\")"),
        (format!("seed = -3\n{}", d2(DOMAIN)), none, "seed", "must be a non-negative integer, found -3"),
        (format!("dimension = 4\n{}", d2(DOMAIN)), none, "dimension", "must be 2 (disks) or 3 (spheres), found 4"),
        (format!("name = \"a/b\"\n{}", d2(DOMAIN)), none, "name", "must not contain path separators"),
        (d2("[domain]\ntype = \"box\"\nmin = [0.0, 5.0]\nmax = [10.0, 1.0]"), none, "domain.min", "on y min = 5 >= max = 1"),
        (
            format!("dimension = 3\n{DOMAIN}\n{RADII}\n{xps_method}"),
            none,
            "domain.min",
            "has 2 coordinates, but dimension = 3",
        ),
        (
            d2("[domain]\ntype = \"sphere\"\ncenter = [0, 0, 0]\nradius = 1.0"),
            none,
            "domain.type",
            "a sphere domain is 3D, but dimension is 2 (the default",
        ),
        (
            format!("dimension = 3\n[domain]\ntype = \"circle\"\ncenter = [0, 0]\nradius = 1.0\n{RADII}\n{xps_method}"),
            none,
            "domain.type",
            "a circle domain is 2D, but dimension = 3",
        ),
        (d2("[domain]\ntype = \"boxx\""), none, "domain.type", "unknown domain type `boxx`; did you mean `box`? (allowed: box, circle"),
        (d2("[domain]\ntype = \"circle\"\ncenter = [0, 0]\nradius = nan"), none, "domain.radius", "must be a finite number"),
        (d2("[domain]\ntype = \"circle\"\ncenter = [0, 0]\nradius = -1"), none, "domain.radius", "must be positive, found -1"),
        (d2("[domain]\ntype = \"circle\"\ncenter = [0, 0, 1]\nradius = 1"), none, "domain.center", "expected 2 numbers, found 3"),
        (
            format!("seed_position = [1, 1]\n{}", d2(DOMAIN)),
            none,
            "seed_position",
            "unknown key; `seed_position` goes in the [domain] table",
        ),
        (d2(&format!("{DOMAIN}seed_position = [1, 2, 3]")), none, "domain.seed_position", "has 3 coordinates, but dimension"),
        (d2(&format!("{DOMAIN}seed_position = [11, 2]")), none, "domain.seed_position", "lies outside the box domain"),
        (r2("[radii]\ntype = \"uniform\"\nmin = 0.3\nmax = 0.2"), none, "radii.min", "min must be below max, found min = 0.3 >= max = 0.2"),
        (r2("[radii]\ntype = \"uniform\"\nmin = \"small\"\nmax = 0.2"), none, "radii.min", "expected a number, found a string (\"small\")"),
        (r2("[radii]\ntype = \"uniform\"\nmax = 0.2"), none, "radii.min", "missing: [radii] needs min = a number"),
        (
            r2("[radii]\ntype = \"discrete\"\nvalues = [0.2, 0.3]\nweights = [0.5, -0.5]"),
            none,
            "radii.weights[1]",
            "weights must not be negative, found -0.5",
        ),
        (
            r2("[radii]\ntype = \"discrete\"\nvalues = [0.2, 0.3]\nweights = [0, 0.0]"),
            none,
            "radii.weights",
            "the weights are all zero",
        ),
        (
            r2("[radii]\ntype = \"histogram\"\nedges = [0.1, 0.3, 0.2]\nweights = [1, 1]"),
            none,
            "radii.edges",
            "must be strictly increasing, but [2] = 0.2 follows [1] = 0.3",
        ),
        (
            r2("[radii]\ntype = \"histogram\"\nedges = [0.1, 0.2, 0.3]\nweights = [1, 1, 1]"),
            none,
            "radii.weights",
            "expected 2 weights (one per bin",
        ),
        (r2("[radii]\ntype = \"gaussian\""), none, "radii.type", "unknown radii type `gaussian` (allowed: constant, uniform, lognormal"),
        (r2("[radii]\ntype = \"constant\"\nvalue = 0.2\nbasis = \"mass\""), none, "radii.basis", "unknown basis `mass`"),
        (
            r2("[radii]\ntype = \"sieve\"\ndiameters = [0.1, 0.2, 0.4]\npassing = [10, 60, 40]"),
            none,
            "radii.passing",
            "cannot decrease with the sieve size",
        ),
        (r2("[radii]\ntype = \"lognormal\"\nmu = -2\nsigma = 0\nmin = 0.1\nmax = 0.5"), none, "radii.sigma", "must be positive"),
        (format!("{DOMAIN}\n{METHOD}"), none, "radii", "missing: the scenario needs radii = a table"),
        (
            format!("dimension = 3\n[domain]\ntype = \"mesh\"\nfile = \"nowhere/bunny.obj\"\nfit = 1.0\n{RADII}\n{xps_method}"),
            none,
            "domain.file",
            "file `nowhere/bunny.obj` not found",
        ),
        (
            format!("dimension = 3\n[domain]\ntype = \"mesh\"\nfile = \"shape.geojson\"\n{RADII}\n{xps_method}"),
            none,
            "domain.file",
            "a mesh file must be .obj, .stl, .ply; `shape.geojson` has `.geojson`",
        ),
        (
            format!("dimension = 3\n[domain]\ntype = \"mesh\"\nfile = \"shape.obj\"\nfit = 1.0\nscale = 2.0\n{RADII}\n{xps_method}"),
            none,
            "domain.scale",
            "give either fit or scale, not both",
        ),
        (d2("[domain]\ntype = \"image\"\nfile = \"slice.png\""), none, "domain.solid", "missing: say which pixels are solid"),
        (d2("[domain]\ntype = \"image\"\nfile = \"slice.png\"\nsolid = 128"), none, "domain.solid", "write threshold = N"),
        (
            d2("[domain]\ntype = \"image\"\nfile = \"slice.raw\"\nsolid = \"black\"\nheight = 3\ndtype = \"u8\""),
            none,
            "domain.width",
            "missing: [domain] needs width = an integer",
        ),
        (
            d2("[domain]\ntype = \"image\"\nfile = \"slice.raw\"\nsolid = \"black\"\nwidth = 5\nheight = 3\ndtype = \"u16\""),
            none,
            "domain.file",
            "the file has 12 bytes, but width 5 x height 3 x 2 bytes (u16) = 30",
        ),
        (
            d2("[domain]\ntype = \"polygon\"\nrings = [[[0, 0], [1, 0], [1, 1]], [[0.2, 0.2], [0.3, 0.2]]]"),
            none,
            "domain.rings[1]",
            "a hole needs at least 3 points, found 2",
        ),
        (
            d2("[domain]\ntype = \"polygon\"\nrings = [[[0, 0], [1, 0], [1, 1]]]\nfile = \"shape.geojson\""),
            none,
            "domain.file",
            "give either rings or file, not both",
        ),
        (m2("[method]\nalgorithm = \"advancing-front\"\nvariant = \"AFMeshOLSISB\""), none, "method.variant", "did you mean `AFMeshOLSISBS`?"),
        (m2("[method]\nalgorithm = \"protosphere\""), none, "method.algorithm", "unknown algorithm `protosphere`; did you mean `xprotosphere`?"),
        (
            format!(
                "dimension = 3\n[domain]\ntype = \"sphere\"\ncenter = [0, 0, 0]\nradius = 1.0\n{RADII}\n{METHOD}[method.relax]\nsteps = 10\n"
            ),
            none,
            "method.relax",
            "applies to compaction only: set compact = true or remove [method.relax]",
        ),
        (
            m2("[method]\nalgorithm = \"advancing-front\"\nols_trigger = { porosity = 0.2, sides = 2 }"),
            none,
            "method.ols_trigger.sides",
            "must be an integer at least 3, found 2",
        ),
        (
            m2("[method]\nalgorithm = \"advancing-front\"\nols_trigger = { porosity = false, sides = false }"),
            none,
            "method.ols_trigger",
            "both conditions are off",
        ),
        (
            m2("[method]\nalgorithm = \"advancing-front\"\ninsertions = 10"),
            none,
            "method.insertions",
            "`insertions` belongs to algorithm = \"xprotosphere\", not advancing-front",
        ),
        (m2("[method]\nalgorithm = \"advancing-front\"\ndensify = 3"), none, "method.densify", "expected a table"),
        (m2("[method]\ninternal_strategy = \"yes\""), none, "method.internal_strategy", "expected true or false, found a string"),
        (m3("oddf = { min = 0.3, max = 0.2 }"), none, "method.oddf.min", "min must not exceed max"),
        (m3("relax = { damping = 1.5 }"), none, "method.relax.damping", "must lie in [0, 1), found 1.5"),
        (
            m3("relax = { integrator = \"verlet\" }"),
            none,
            "method.relax.integrator",
            "unknown relaxation integrator `verlet` (allowed: fire, paper)",
        ),
        (
            m3("relax = { dt_max = 50 }"),
            none,
            "method.relax.dt_max",
            "must lie in [0.02, 20] (FIRE's largest step over the stable step), found 50",
        ),
        (
            m3("relax = { stall_steps = 5 }"),
            none,
            "method.relax.stall_steps",
            "must be an integer between 10 and 1000000, found 5",
        ),
        (
            m3("relax = { local_reach = -1 }"),
            none,
            "method.relax.local_reach",
            "must lie in [0, 1000] (largest radii; 0 = off), found -1",
        ),
        (m3("inflate = 0.9"), none, "method.inflate", "must lie in [1, 1.5] (a radius factor; 1 = off), found 0.9"),
        (m3("swap_tries = 5000"), none, "method.swap_tries", "must be an integer between 0 and 1024, found 5000"),
        (m3("variant = \"AFMesh\""), none, "method.variant", "belongs to algorithm = \"advancing-front\""),
        (m3("grid = 1.5"), none, "method.grid", "expected an integer, found a float (1.5)"),
        (
            format!("{DOMAIN}\n{RADII}\n{METHOD}\n[output]\nformats = [\"csv\", \"vtu\"]"),
            none,
            "output.formats[1]",
            "unknown output format `vtu`; did you mean `vtk`? (allowed: csv, json, vtk",
        ),
        (format!("{DOMAIN}\n{RADII}\n{METHOD}\n[output]\nformat = [\"csv\"]"), none, "output.format", "did you mean `formats`?"),
        (format!("reference = 3\n{}", d2(DOMAIN)), none, "reference", "expected a table, found an integer (3)"),
        (d2(DOMAIN), &["seed"], "override `seed`", "expected KEY=VALUE"),
        (d2(DOMAIN), &["=3"], "override `=3`", "the key before `=` is empty"),
        (d2(DOMAIN), &["seed=1", "seed.x=1"], "override `seed.x=1`", "`seed` is an integer (1), not a table"),
        (d2(DOMAIN), &["output.formats=[csv"], "override `output.formats=[csv`", "cannot read `[csv` as a TOML value"),
        (d2(DOMAIN), &["method.max_rejections=lots"], "method.max_rejections", "expected an integer, found a string (\"lots\")"),
        (d2(DOMAIN), &["method.variant=AF17"], "method.variant", "unknown advancing-front variant `AF17`"),
        ("seed = 1\nname = \"x\n".to_string(), none, "line 2, column", "TOML syntax error"),
    ];
    assert!(cases.len() >= 25);

    let dir = fixture_dir();
    let mut failures = Vec::new();
    for (i, (text, overrides, key, fragment)) in cases.iter().enumerate() {
        let path = dir.path().join(format!("case{i}.toml"));
        fs::write(&path, text).unwrap();
        let overrides: Vec<String> = overrides.iter().map(|s| s.to_string()).collect();
        let file = path.display().to_string();
        match load_scenario(&path, &overrides) {
            Ok(_) => failures.push(format!("case {i} ({key}) was accepted:\n{text}")),
            Err(e) => {
                println!("case {i}:\n{e}");
                let prefix = format!("{file}: {key}");
                let hit = e.to_string().lines().any(|l| l.starts_with(&prefix) && l.contains(fragment));
                if !hit {
                    failures.push(format!("case {i}: no line starts with `{prefix}` and contains `{fragment}`:\n{e}"));
                }
            }
        }
    }
    assert!(failures.is_empty(), "{}", failures.join("\n\n"));
}

#[test]
fn all_problems_are_reported_together() {
    let text = "dimenson = 2\nseed = -1\n[domain]\ntype = \"box\"\nmin = [0, 0]\nmax = [-1, 1]\n\
                [radii]\ntype = \"uniform\"\nmin = 0.5\nmax = 0.1\n[output]\nformats = [\"png\", \"gif\"]\n";
    let e = parse_scenario(text, None, Path::new("."), &[]).unwrap_err();
    let keys: Vec<&str> = e.problems().iter().map(|p| p.key.as_str()).collect();
    for k in ["dimenson", "seed", "domain.min", "radii.min", "output.formats[1]"] {
        assert!(keys.contains(&k), "{k} missing from {keys:?}");
    }
    assert_eq!(e.to_string().lines().count(), e.problems().len());
    assert!(e.problems().iter().all(|p| p.file == "<inline>"));
}

#[test]
fn overrides_round_trip() {
    let text = format!(
        "name = \"base\"\n{DOMAIN}\n{RADII}\n[method]\nalgorithm = \"advancing-front\"\nvariant = \"AFMeshOLS\"\n"
    );
    let overrides: Vec<String> = [
        "seed=7",
        "method.variant=AF16",
        "output.formats=[\"csv\",\"vtk\"]",
        "name=my run",
        "method.ols_trigger.sides=6",
        "method.ols_trigger.porosity=false",
        "radii.max = 0.25",
    ]
    .iter()
    .map(|s| s.to_string())
    .collect();
    let sc = parse_scenario(&text, None, Path::new("."), &overrides).unwrap();
    assert_eq!(sc.seed, 7);
    assert_eq!(sc.name, "my run", "an unparsable value falls back to a string");
    assert_eq!(sc.output.formats, vec![Format::Csv, Format::Vtk]);
    assert_eq!(sc.radii.distribution, RadiusDistribution::Uniform { min: 0.1, max: 0.25 });
    let a = af(&sc);
    assert_eq!(a.variant, Variant::AF16);
    assert!(
        a.ranking == grainpack_core::pack2d::Ranking::Df && !a.outer_loop_strategy,
        "AF16's defaults, not AFMeshOLS's"
    );
    assert_eq!((a.ols_trigger.porosity, a.ols_trigger.sides), (None, Some(6)));
    // the effective table records the overrides, for metadata
    assert_eq!(sc.effective["seed"].as_integer(), Some(7));
    assert_eq!(sc.effective["method"]["variant"].as_str(), Some("AF16"));
    assert_eq!(sc.effective["output"]["formats"].as_array().unwrap().len(), 2);
    assert_eq!(sc.effective["method"]["ols_trigger"]["sides"].as_integer(), Some(6));
    // and the effective table is itself a scenario that gives the same result
    let again = scenario_from_table(sc.effective.clone(), None, Path::new("."), &[]).unwrap();
    assert_eq!((again.seed, &again.name, &again.method), (sc.seed, &sc.name, &sc.method));
    assert_eq!(again.output, sc.output);
    // a single-string format from an unquoted override
    let one = parse_scenario(&text, None, Path::new("."), &["output.formats=vtk".to_string()]).unwrap();
    assert_eq!(one.output.formats, vec![Format::Vtk]);
}

#[test]
fn switches_override_variant_defaults() {
    let text = format!(
        "{DOMAIN}\n{RADII}\n[method]\nvariant = \"AFMeshOLSIS\"\ninternal_strategy = false\nboundary_strategy = true\n\
         contact_tolerance = 0.1\ndensify = true\nmax_rejections = 0\nreseed = false\n"
    );
    let sc = parse_scenario(&text, None, Path::new("."), &[]).unwrap();
    let a = af(&sc);
    assert!(!a.internal_strategy && a.outer_loop_strategy && a.boundary_strategy);
    assert!(!a.reseed, "method.reseed = false turns the 2D reseeding off");
    assert_eq!(a.contact_tolerance, 0.1);
    assert_eq!(a.max_rejections, 0);
    assert_eq!(a.densify, Some(grainpack_core::pack2d::Densify { holes: true, boundary_min_radius: None }));
    assert_eq!(sc.method.contact_tolerance(), 0.1);
}

#[test]
fn defaults_fill_what_is_not_written() {
    let sc = parse_scenario(&format!("{DOMAIN}\n{RADII}"), None, Path::new("."), &[]).unwrap();
    assert_eq!((sc.name.as_str(), sc.dimension, sc.seed), ("scenario", 2, 1));
    assert_eq!(sc.display_file(), "<inline>");
    assert_eq!(af(&sc).variant, Variant::AFMesh, "2D without [method]: advancing front, AFMesh");
    assert!(af(&sc).reseed, "2D reseeding is on by default");
    assert_eq!(sc.output, OutputSpec::default());
    assert!(sc.reference.is_none());

    let text3 =
        format!("dimension = 3\n[domain]\ntype = \"cylinder\"\ncenter = [0, 0, 0]\nradius = 1\nheight = 2\n{RADII}");
    let sc3 = parse_scenario(&text3, None, Path::new("."), &[]).unwrap();
    assert_eq!(xps(&sc3), &XpsSpec::default(), "3D without [method]: XProtoSphere with the paper's defaults");
    assert_eq!(sc3.domain.spec, DomainSpec::Cylinder { center: [0.0, 0.0, 0.0], radius: 1.0, height: 2.0 });
    let relax = |sc: &Scenario| (xps(sc).params.relax.unwrap().stall_steps, xps(sc).params.local_reach);
    assert_eq!(relax(&sc3), (grainpack_core::dem::STALL_STEPS, 0.0));
    // the faster settings, written and from the command line
    let fast = parse_scenario(
        &format!(
            "{text3}
[method]
relax = {{ stall_steps = 100 }}"
        ),
        None,
        Path::new("."),
        &["method.relax.local_reach=2".to_string()],
    )
    .unwrap();
    assert_eq!(relax(&fast), (100, 2.0));
}

/// Parses `[method]` lines of a 3D XProtoSphere scenario; the problems as `key: message`.
fn xps_problems(method: &str) -> Vec<String> {
    let text = format!(
        "dimension = 3\n[domain]\ntype = \"sphere\"\ncenter = [0, 0, 0]\nradius = 1\n{RADII}\n\
         [method]\nalgorithm = \"xprotosphere\"\n{method}"
    );
    match parse_scenario(&text, None, Path::new("."), &[]) {
        Ok(_) => Vec::new(),
        Err(e) => e.problems().iter().map(|p| format!("{}: {}", p.key, p.message)).collect(),
    }
}

#[test]
fn xps_ranges_are_the_cores_one_message_each() {
    // the reader and the core once disagreed on these: each is now one message naming the key
    let cases = [
        ("relax = { damping = 1 }", "method.relax.damping: must lie in [0, 1), found 1"),
        ("overlap_tolerance = 1.5", "method.overlap_tolerance: must lie in [0, 1], found 1.5"),
        ("overlap_tolerance = -0.1", "method.overlap_tolerance: must lie in [0, 1], found -0.1"),
        ("cooling_k = 0", "method.cooling_k: must be a positive number, found 0"),
        ("cooling_k = -1", "method.cooling_k: must be a positive number, found -1"),
        ("relax = { restitution = 1.2 }", "method.relax.restitution: must lie in [0, 1], found 1.2"),
        ("relax = { stiffness = 0 }", "method.relax.stiffness: must be a positive number, found 0"),
    ];
    for (method, want) in cases {
        assert_eq!(xps_problems(method), [want], "{method}");
    }
    // values the reader refused and the core accepted, or the other way, that are now usable
    for ok in ["overlap_tolerance = 0", "oddf = { min = 0.1, max = 0.1 }", "relax = { steps = 0, damping = 0.9 }"] {
        assert_eq!(xps_problems(ok), Vec::<String>::new(), "{ok}");
    }
    // the relaxation's keys are checked even when it is off, and every problem is reported
    let both = xps_problems("cooling_k = 0\nrelax = { steps = 0, damping = 2 }");
    assert_eq!(
        both,
        ["method.cooling_k: must be a positive number, found 0", "method.relax.damping: must lie in [0, 1), found 2"]
    );
    // the reader's defaults are the core's
    assert_eq!(XpsSpec::default().params, grainpack_core::xps::XpsParams::default());
}

#[test]
fn distributions_convert_to_core_specs() {
    let cases = [
        ("type = \"constant\"\nvalue = 0.25", RadiusDistribution::Constant { value: 0.25 }),
        (
            "type = \"lognormal\"\nmu = -2.0\nsigma = 0.5\nmin = 0.03\nmax = 0.5",
            RadiusDistribution::LogNormal { mu: -2.0, sigma: 0.5, min: 0.03, max: 0.5 },
        ),
        (
            "type = \"normal\"\nmean = 0.3\nstd = 0.05\nmin = 0.2\nmax = 0.4",
            RadiusDistribution::Normal { mean: 0.3, std: 0.05, min: 0.2, max: 0.4 },
        ),
        (
            "type = \"discrete\"\nvalues = [0.2, 0.28]",
            RadiusDistribution::Discrete { values: vec![0.2, 0.28], weights: vec![1.0, 1.0] },
        ),
        (
            // written coarsest first, as soil gradation tables often are
            "type = \"sieve\"\ndiameters = [2.0, 1.0, 0.5]\npassing = [100, 50, 0]",
            RadiusDistribution::Sieve { diameters: vec![0.5, 1.0, 2.0], passing: vec![0.0, 50.0, 100.0] },
        ),
    ];
    for (radii, expected) in cases {
        let text = format!("{DOMAIN}\n[radii]\n{radii}\nbasis = \"volume\"\n");
        let sc = parse_scenario(&text, None, Path::new("."), &[]).unwrap_or_else(|e| panic!("{radii}: {e}"));
        assert_eq!(sc.radii.distribution, expected);
        assert_eq!(sc.radii.basis, Basis::Volume);
    }
}

#[test]
fn files_resolve_from_the_scenario_folder() {
    let dir = fixture_dir();
    let sub = dir.path().join("cases");
    fs::create_dir(&sub).unwrap();
    let path = sub.join("mesh.toml");
    fs::write(
        &path,
        format!(
            "dimension = 3\n[domain]\ntype = \"mesh\"\nfile = \"../shape.obj\"\nscale = 2\nallow_open = true\n\
             allow_self_intersection = true\n{RADII}"
        ),
    )
    .unwrap();
    let sc = load_scenario(&path, &[]).unwrap();
    assert_eq!(sc.name, "mesh");
    assert_eq!(sc.file.as_deref(), Some(path.as_path()));
    assert_eq!(sc.base_dir, sub);
    assert_eq!(sc.display_file(), path.display().to_string());
    match &sc.domain.spec {
        DomainSpec::Mesh { file, fit, scale, allow_open, allow_self_intersection } => {
            assert_eq!(fs::canonicalize(file).unwrap(), fs::canonicalize(dir.path().join("shape.obj")).unwrap());
            assert_eq!(
                (*fit, *scale, *allow_open, *allow_self_intersection),
                (None, Some(2.0), Some(true), Some(true))
            );
        }
        other => panic!("{other:?}"),
    }

    let raw = sub.join("raw.toml");
    fs::write(
        &raw,
        format!(
            "[domain]\ntype = \"image\"\nfile = \"../slice.raw\"\nthreshold = 100\nwidth = 4\nheight = 3\n\
             dtype = \"uint8\"\npixel_size = 0.5\n{RADII}"
        ),
    )
    .unwrap();
    let sc = load_scenario(&raw, &[]).unwrap();
    match &sc.domain.spec {
        DomainSpec::Image { solid, pixel_size, raw, .. } => {
            assert_eq!(*solid, Solid::Threshold(100.0));
            assert_eq!(*pixel_size, 0.5);
            assert_eq!(*raw, Some(RawLayout { width: 4, height: 3, dtype: RawDtype::U8 }));
        }
        other => panic!("{other:?}"),
    }
}

#[test]
fn unreadable_scenario_file_is_one_problem() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("absent.toml");
    let e = load_scenario(&path, &[]).unwrap_err();
    assert_eq!(e.problems().len(), 1);
    assert!(e.to_string().starts_with(&format!("{}: cannot read the scenario file", path.display())), "{e}");
}

#[test]
fn syntax_errors_give_line_and_column() {
    let e = parse_scenario("seed = 1\n\n[domain\n", Some(Path::new("s.toml")), Path::new("."), &[]).unwrap_err();
    let p = &e.problems()[0];
    assert_eq!(p.file, "s.toml");
    assert!(p.key.starts_with("line 3, column "), "{p:?}");
    assert!(p.message.starts_with("TOML syntax error"), "{p:?}");
}

/// A 3D box scenario with the advancing front and the given `[method]` lines.
fn af3d_scenario(method: &str) -> Result<Scenario, ScenarioError> {
    let text = format!(
        "dimension = 3\n[domain]\ntype = \"box\"\nmin = [0, 0, 0]\nmax = [1, 1, 1]\nseed_position = [0.5, 0.5, 0.5]\n\
         [radii]\ntype = \"uniform\"\nmin = 0.02\nmax = 0.04\n[method]\nalgorithm = \"advancing-front\"\n{method}"
    );
    parse_scenario(&text, None, Path::new("."), &[])
}

#[test]
fn af3d_keys_parse_into_the_cores_parameters() {
    let sc = af3d_scenario(
        "ranking = \"contacts\"\nmax_rejections = 3\nmax_queue_size = 4\nwall_candidates = false\n\
         reseed = false\nseed_at_wall = false\ncontact_tolerance = 0.1",
    )
    .unwrap();
    let MethodSpec::AdvancingFront3(spec) = &sc.method else { panic!("expected the 3D front, got {:?}", sc.method) };
    let p = &spec.params;
    assert_eq!(p.ranking, grainpack_core::pack3d::Ranking3::Contacts);
    assert_eq!((p.max_rejections, p.max_queue_size), (3, 4));
    assert!(!p.wall_candidates && !p.reseed && !p.seed_at_wall);
    assert_eq!(p.seed_position, Some([0.5, 0.5, 0.5]), "domain.seed_position starts the front");
    assert_eq!(spec.contact_tolerance, 0.1);
    assert_eq!(sc.method.algorithm(), "advancing-front");
    // the defaults are the core's
    let sc = af3d_scenario("").unwrap();
    let MethodSpec::AdvancingFront3(spec) = &sc.method else { panic!() };
    let defaults = grainpack_core::pack3d::Af3dParams { seed_position: Some([0.5, 0.5, 0.5]), ..Default::default() };
    assert_eq!(spec.params, defaults);
}

#[test]
fn af3d_reads_compact_and_refuses_2d_only_keys_with_one_message_each() {
    let msg = |method: &str| {
        af3d_scenario(method)
            .unwrap_err()
            .problems()
            .iter()
            .map(|p| format!("{}: {}", p.key, p.message))
            .collect::<Vec<_>>()
    };
    // compact = true with its relaxation settings, checked by the core's ranges
    let compact_of = |method: &str| {
        let sc = af3d_scenario(method).unwrap();
        let MethodSpec::AdvancingFront3(spec) = &sc.method else { panic!("expected the 3D front") };
        spec.compact
    };
    let cp = compact_of("compact = true\n[method.relax]\nsteps = 500\ndamping = 0.1").expect("compaction on");
    assert_eq!((cp.relax.steps, cp.relax.damping), (500, 0.1));
    let bad_relax = msg("compact = true\n[method.relax]\ndamping = 1.5\nstepz = 3");
    assert_eq!(bad_relax.len(), 2, "{bad_relax:?}");
    assert!(bad_relax.iter().any(|m| m.starts_with("method.relax.damping:")), "{bad_relax:?}");
    assert!(bad_relax.iter().any(|m| m.starts_with("method.relax.stepz:")), "{bad_relax:?}");
    let variant = msg("variant = \"AFMesh\"");
    assert_eq!(variant.len(), 1, "{variant:?}");
    assert!(variant[0].contains("2D advancing front"), "{variant:?}");
    let bad = msg("ranking = \"dff\"\nmax_queue_size = 0");
    assert_eq!(bad.len(), 2, "{bad:?}");
    assert!(bad[0].starts_with("method.ranking:") && bad[0].contains("df"), "{bad:?}");
    assert!(bad[1].starts_with("method.max_queue_size:"), "{bad:?}");
    // compact = false is the default and accepted
    assert!(compact_of("compact = false").is_none());
}

#[test]
fn periodic_cells_parse_as_boxes_do() {
    let text = format!("[domain]\ntype = \"periodic\"\nmin = [0.0, 1.0]\nmax = [2.0, 3.0]\n{RADII}{METHOD}");
    let sc = parse_scenario(&text, None, Path::new("."), &[]).unwrap();
    assert_eq!(sc.domain.spec, DomainSpec::Periodic { min: vec![0.0, 1.0], max: vec![2.0, 3.0] });
    assert_eq!((sc.domain.spec.type_name(), sc.domain.spec.dimension()), ("periodic", 2));
    let bad = "[domain]\ntype = \"periodic\"\nmin = [0.0, 1.0]\nmax = [2.0, 1.0]\n";
    let e = parse_scenario(&format!("{bad}{RADII}{METHOD}"), None, Path::new("."), &[]).unwrap_err();
    assert!(e.to_string().contains("domain.min: min must be below max"), "{e}");
}

#[test]
fn targets_parse_and_the_unreachable_ones_are_refused() {
    let with = |t: &str| parse_scenario(&format!("{DOMAIN}{RADII}{METHOD}[target]\n{t}\n"), None, Path::new("."), &[]);
    let t = with("porosity = 0.3").unwrap().target.unwrap();
    assert!((t.solid_fraction - 0.7).abs() < 1e-15 && t.key == "porosity");
    assert_eq!(with("solid_fraction = 0.6").unwrap().target.unwrap().solid_fraction, 0.6);
    assert_eq!(t.shake, super::target::SHAKE_SWEEPS_DEFAULT);
    assert_eq!(with("porosity = 0.3\nshake = 0").unwrap().target.unwrap().shake, 0);
    let message = |t: &str| with(t).unwrap_err().to_string();
    assert!(message("porosity = 0.3\nsolid_fraction = 0.7").contains("not both"));
    assert!(message("porosity = 1.5").contains("strictly between 0 and 1"));
    let dense = message("porosity = 0.1");
    assert!(dense.contains("target.porosity: 0.1 is denser than the method reaches"), "{dense}");
    assert!(dense.contains("solid fraction 0.05 .. 0.8"), "{dense}");
    assert!(message("porosity = 0.99").contains("looser than"));
    assert!(message("zzz = 1").contains("target.zzz: unknown key"));
    assert!(message("porosity = 0.3\nshake = -1").contains("target.shake"));
    assert!(message("porosity = 0.3\nshake = 0.5").contains("target.shake"));
}
