//! Kinematics files against the built-in models: URDFs in the makers' ROS layouts and DH tables in
//! YAML give the same T6 as the built-in DH tables, to 1e-12, on random joint vectors; and their
//! mistakes are refused with the place they are at.
#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)] // a test: a failed unwrap stops it, as it should

use handeye::Transform;
use handeye::kinematics::{Chain, RobotModel};
use handeye_io::{ChainProblem, KinematicsSpec, Reason, parse_dh_table, parse_urdf};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use std::path::{Path, PathBuf};

fn data(name: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../../tests/data/kinematics")
        .join(name)
}

fn urdf(name: &str, base: Option<&str>, tip: Option<&str>) -> Chain {
    let text = std::fs::read_to_string(data(name)).unwrap();
    parse_urdf(name, &text, base, tip).unwrap().chain
}

fn gap(a: &Transform, b: &Transform) -> f64 {
    (a.to_matrix() - b.to_matrix()).abs().max()
}

fn agree(a: &Chain, b: &Chain, seed: u64) -> f64 {
    assert_eq!(a.joint_names(), b.joint_names());
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    (0..200)
        .map(|_| {
            let q: Vec<f64> = (0..a.joints.len()).map(|_| rng.random_range(-6.3..6.3)).collect();
            gap(&a.base_t_tip(&q).unwrap(), &b.base_t_tip(&q).unwrap())
        })
        .fold(0.0, f64::max)
}

#[test]
fn every_built_in_model_equals_its_urdf() {
    for name in RobotModel::ALL.map(RobotModel::name) {
        let model = name.parse::<RobotModel>().unwrap().table();
        let (base, tip) = (model.base_frame.as_str(), model.tip_frame.as_str());
        let from_urdf = urdf(&format!("{name}.urdf"), Some(base), Some(tip));
        let worst = agree(&model.chain(), &from_urdf, 7);
        assert!(worst < 1e-12, "{name}: {worst:e}");
        assert_eq!(
            (from_urdf.base_frame.as_str(), from_urdf.tip_frame.as_str()),
            (base, tip)
        );
    }
}

/// ur_description's root is `base_link`, turned 180° about z from the controller's `base`: poses
/// in it differ from the pendant's by that turn, which is why the model's chain starts at `base`.
#[test]
fn the_urdf_root_of_a_ur_is_not_the_pendant_frame() {
    let q = [0.3, -1.2, 1.0, -0.5, 0.7, 0.1];
    let from_base = urdf("ur5e.urdf", Some("base"), Some("tool0")).base_t_tip(&q).unwrap();
    let from_root = urdf("ur5e.urdf", None, Some("tool0")).base_t_tip(&q).unwrap();
    let turn = nalgebra::Matrix3::from_diagonal(&nalgebra::Vector3::new(-1.0, -1.0, 1.0));
    assert!((from_root.translation - turn * from_base.translation).norm() < 1e-12);
    assert!((from_root.rotation - turn * from_base.rotation).abs().max() < 1e-12);
}

/// The Panda's description ends at the hand's TCP: the flange and a --tool of the hand give it.
#[test]
fn the_panda_urdf_ends_at_the_hand() {
    let tcp = urdf("panda.urdf", None, None);
    assert_eq!(tcp.tip_frame, "panda_hand_tcp");
    let half = (-std::f64::consts::PI / 8.0).sin_cos();
    let hand =
        Transform::from_quaternion(nalgebra::Vector3::new(0.0, 0.0, 0.1034), [half.1, 0.0, 0.0, half.0]).unwrap();
    let with_tool = "panda"
        .parse::<RobotModel>()
        .unwrap()
        .table()
        .chain()
        .with_tool(hand, "tcp");
    assert!(agree(&tcp, &with_tool, 3) < 1e-12);
}

#[test]
fn dh_tables_in_yaml_equal_the_models() {
    for (file, model) in [("ur5e-dh.yaml", "ur5e"), ("panda-dh.yaml", "panda")] {
        let text = std::fs::read_to_string(data(file)).unwrap();
        let table = parse_dh_table(file, &text).unwrap();
        let model = model.parse::<RobotModel>().unwrap().table();
        assert_eq!(table.convention, model.convention, "{file}");
        let worst = agree(&table.chain(), &model.chain(), 5);
        // The Panda's table is in millimetres and degrees: converting them costs a few ulps.
        assert!(worst < 1e-12, "{file}: {worst:e}");
    }
}

/// The loader picks the reader by the file and applies the convention asked for.
#[test]
fn the_loader_reads_both_kinds_and_the_models() {
    let load = |spec: KinematicsSpec| spec.load(None).unwrap();
    let by_file = load(KinematicsSpec::File {
        path: data("ur5e-dh.yaml"),
        base_link: None,
        tip_link: None,
    });
    let by_model = load(KinematicsSpec::Model(RobotModel::Ur5e));
    assert!(agree(&by_file.chain, &by_model.chain, 1) < 1e-12);
    assert!(by_file.table.is_some());
    let urdf = load(KinematicsSpec::File {
        path: data("ur5e.urdf"),
        base_link: Some("base".into()),
        tip_link: Some("tool0".into()),
    });
    assert!(urdf.table.is_none());
    assert!(agree(&urdf.chain, &by_model.chain, 2) < 1e-12);
    let other = KinematicsSpec::Model(RobotModel::Ur5e)
        .load(Some(handeye::kinematics::DhConvention::Modified))
        .unwrap();
    assert!(agree(&other.chain, &by_model.chain, 2) > 0.01);
}

fn urdf_error(text: &str, base: Option<&str>, tip: Option<&str>) -> handeye_io::InputError {
    parse_urdf("r.urdf", text, base, tip).unwrap_err()
}

const TWO_LINKS: &str = "<robot name=\"r\">\n  <link name=\"a\"/>\n  <link name=\"b\"/>\n  <link name=\"c\"/>\n  \
<joint name=\"j1\" type=\"revolute\">\n    <parent link=\"a\"/><child link=\"b\"/><axis xyz=\"0 0 1\"/>\n  </joint>\n  \
<joint name=\"j2\" type=\"TYPE\">\n    <parent link=\"a\"/><child link=\"c\"/><axis xyz=\"AXIS\"/>\n  </joint>\n</robot>\n";

#[test]
fn urdf_mistakes_are_refused_where_they_are() {
    // Not XML: the line where the parser stopped.
    let e = urdf_error("<robot name=\"r\">\n<link name=\"a\">\n</robot>\n", None, None);
    assert_eq!(e.line, Some(3), "{e}");
    assert!(matches!(e.reason, Reason::Xml { .. }), "{e}");
    assert!(e.to_string().starts_with("r.urdf:3: not well-formed XML"), "{e}");
    // Two leaves and no tip named: both listed.
    let two = TWO_LINKS.replace("TYPE", "revolute").replace("AXIS", "1 0 0");
    let e = urdf_error(&two, None, None);
    assert!(
        matches!(&e.reason, Reason::Chain(p) if matches!(&**p, ChainProblem::NoUniqueLeaf { leaves } if leaves == &["b", "c"])),
        "{e}"
    );
    assert!(e.to_string().contains("name the tip link"), "{e}");
    assert_eq!(e.fix(), Some(handeye_io::Fix::NameLink(handeye_io::LinkRole::Tip)));
    // Naming the tip resolves it; a tip not below the base, or a link that is not there, does not.
    assert_eq!(
        parse_urdf("r.urdf", &two, None, Some("c")).unwrap().chain.joint_names(),
        ["j2"]
    );
    let e = urdf_error(&two, Some("b"), Some("c"));
    assert!(
        matches!(&e.reason, Reason::Chain(p) if matches!(**p, ChainProblem::NotBelow { .. })),
        "{e}"
    );
    let e = urdf_error(&two, None, Some("hand"));
    assert!(e.to_string().contains("the tip link 'hand' is not a link"), "{e}");
    assert!(!e.to_string().contains("--"), "a library spells no flag: {e}");
    // A joint's own problem is placed at its element.
    let zero = TWO_LINKS.replace("TYPE", "revolute").replace("AXIS", "0 0 0");
    let e = urdf_error(&zero, None, Some("c"));
    assert_eq!(e.line, Some(8), "{e}");
    assert!(
        matches!(&e.reason, Reason::Chain(p) if matches!(**p, ChainProblem::ZeroAxis { .. })),
        "{e}"
    );
    let floating = TWO_LINKS.replace("TYPE", "floating").replace("AXIS", "1 0 0");
    let e = urdf_error(&floating, None, Some("c"));
    assert_eq!(e.line, Some(8), "{e}");
    assert!(e.to_string().contains("floating"), "{e}");
    // An unknown joint type, at its joint's line.
    let banana = TWO_LINKS.replace("TYPE", "banana").replace("AXIS", "1 0 0");
    let e = urdf_error(&banana, None, Some("c"));
    assert!(
        matches!(e.reason, Reason::Urdf { .. }) && e.to_string().contains("banana") && e.line == Some(8),
        "{e}"
    );
    // What a chain needs but the file lacks or misspells, each at its element's line.
    for (from, to, says) in [
        ("<parent link=\"a\"/>", "<parent/>", "<parent> has no link="),
        ("<child link=\"c\"/>", "", "has no <child>"),
        ("xyz=\"1 0 0\"", "xyz=\"1 0\"", "is not three numbers"),
        ("type=\"revolute\"", "", "has no type="),
    ] {
        let text = TWO_LINKS.replace("TYPE", "revolute").replace("AXIS", "1 0 0");
        assert!(text.contains(from), "{from} not in {text}");
        let e = urdf_error(&text.replacen(from, to, 1), None, Some("c"));
        assert!(
            matches!(e.reason, Reason::Urdf { .. }) && e.to_string().contains(says),
            "{from}: {e}"
        );
        assert!(e.line.is_some_and(|l| (5..=9).contains(&l)), "{from}: {e}");
    }
    // Not a robot.
    let e = urdf_error("<sdf/>", None, None);
    assert!(e.to_string().contains("not <robot>"), "{e}");
}

#[test]
fn dh_table_mistakes_are_refused() {
    let err = |text: &str| parse_dh_table("t.yaml", text).unwrap_err().to_string();
    let e = err("convention: standard\njoints:\n  - {a: 0, alpha: 0, d: 0, thta: 1}\n");
    assert!(e.starts_with("t.yaml:3:") && e.contains("thta"), "{e}");
    let e = err("convention: paul-ish\njoints:\n  - {a: 0, alpha: 0}\n");
    assert!(e.contains("standard") && e.contains("modified"), "{e}");
    let e = err("convention: modified\njoints:\n  - {a: 0, alpha: 0, limits: [2, 1]}\n");
    assert!(e.contains("lower limit 2 is above upper limit 1"), "{e}");
    let e = err("convention: modified\njoints:\n  - {a: 0, alpha: 0, theta: 1, offset: 1}\n");
    assert!(e.contains("not both"), "{e}");
    let e = err("convention: modified\njoints:\n  - {a: 0, alpha: 0, type: fixed}\n");
    assert!(e.contains("no row is a joint"), "{e}");
    let e = err("convention: standard\njoints:\n  - {a: 0, alpha: 0, a: 1}\n");
    assert!(e.contains("duplicate"), "{e}");
}

/// A station file with pictures whose robot columns are joints: the poses are the flange's at them.
#[test]
fn picture_stations_read_their_robot_poses_from_joints() {
    let dir = std::env::temp_dir().join(format!("handeye-joint-images-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let file = dir.join("stations.csv");
    std::fs::write(
        &file,
        "image,joint_1,joint_2,joint_3,joint_4,joint_5,joint_6\na.png,0,0,0,0,0,0\nb.png,10,-90,20,0,30,0\n",
    )
    .unwrap();
    let source = handeye_io::StationSource {
        joints: Some(handeye_io::JointLayout {
            kinematics: KinematicsSpec::Model(RobotModel::Ur5e),
            degrees: true,
            millimetres: false,
            tool: None,
            dh_convention: None,
        }),
        ..handeye_io::StationSource::file(&file)
    };
    let read = source.read_images().unwrap();
    assert_eq!(read.images, ["a.png", "b.png"]);
    assert_eq!(read.lines, [2, 3]);
    let chain = "ur5e".parse::<RobotModel>().unwrap().table().chain();
    let q = [10f64, -90.0, 20.0, 0.0, 30.0, 0.0].map(f64::to_radians);
    assert!(gap(&read.robot[1], &chain.base_t_tip(&q).unwrap()) < 1e-15);
    assert!(gap(&read.robot[0], &chain.base_t_tip(&[0.0; 6]).unwrap()) < 1e-15);
    let _ = std::fs::remove_dir_all(&dir);
}
