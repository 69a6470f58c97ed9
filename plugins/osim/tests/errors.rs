//! Bad input gives clear errors with file and line (never a panic): malformed XML, a missing file,
//! a NaN in a property, an unknown socket, an unknown joint or function type, errors in an upgraded
//! OpenSim 3.x file (which name the line of the file as written).
//! Plus a property test: mutated and truncated `.osim` text never panics.

use std::path::{Path, PathBuf};

use paleomech_osim::{OsimError, import_osim, import_osim_str};
use proptest::prelude::*;

const SCHEMA: &str = include_str!("data/schema_dump_condensed.osim");

fn import(text: &str) -> Result<paleomech_osim::ImportReport, OsimError> {
    import_osim_str(text, Path::new("test.osim"), &[])
}

/// Line (1-based) of the first occurrence of `needle` in `text`.
fn line_of(text: &str, needle: &str) -> u32 {
    let at = text.find(needle).expect("needle in fixture");
    text[..at].matches('\n').count() as u32 + 1
}

#[test]
fn fixture_imports_cleanly() {
    let r = import(SCHEMA).unwrap();
    assert_eq!(r.model.bodies.len(), 4);
    assert_eq!(r.model.joints.len(), 4);
    // cj: 3, pin: 1, ball: 3, weld: 0.
    assert_eq!(r.model.coordinates.len(), 7);
    assert_eq!(r.model.muscles.len(), 2);
    // The fixture's wrap objects wc/we are referenced but the condensed dump has no
    // WrapObjectSet, so the fixture below adds them.
}

#[test]
fn malformed_xml_names_file_line_and_column() {
    let text = SCHEMA.replacen("<mass>1</mass>", "<mass>1</mas>", 1);
    let e = import(&text).unwrap_err();
    let line = line_of(&text, "</mas>");
    match &e {
        OsimError::Xml { file, line: l, .. } => {
            assert_eq!(file, "test.osim");
            assert_eq!(*l, line);
        }
        other => panic!("expected an XML error, got {other}"),
    }
    assert!(
        e.to_string().starts_with(&format!("test.osim:{line}:")),
        "{e}"
    );
}

#[test]
fn missing_file_names_the_path() {
    let p = PathBuf::from("/nonexistent/folder/model.osim");
    let e = import_osim(&p).unwrap_err();
    assert!(matches!(e, OsimError::Io { .. }));
    assert!(
        e.to_string().contains("/nonexistent/folder/model.osim"),
        "{e}"
    );
}

#[test]
fn nan_in_a_property_names_element_and_line() {
    let text = SCHEMA.replacen(
        "<mass_center>0 -0.10000000000000001 0</mass_center>",
        "<mass_center>0 NaN 0</mass_center>",
        1,
    );
    let e = import(&text).unwrap_err();
    let line = line_of(&text, "<mass_center>0 NaN 0");
    let s = e.to_string();
    assert!(s.starts_with(&format!("test.osim:{line}:")), "{s}");
    assert!(s.contains("Body[b2]/mass_center"), "{s}");
    assert!(s.contains("not a finite number"), "{s}");
}

#[test]
fn unknown_socket_names_element_and_line() {
    let text = SCHEMA.replacen(
        "<socket_parent_frame>/bodyset/b2</socket_parent_frame>\n\t\t\t\t\t\t\t\t\t<location>0.02 -0.1",
        "<socket_parent_frame>/bodyset/nowhere</socket_parent_frame>\n\t\t\t\t\t\t\t\t\t<location>0.02 -0.1",
        1,
    );
    assert_ne!(text, SCHEMA, "fixture edit applied");
    let e = import(&text).unwrap_err();
    let line = line_of(&text, "/bodyset/nowhere");
    let s = e.to_string();
    assert!(s.starts_with(&format!("test.osim:{line}:")), "{s}");
    assert!(s.contains("unknown socket '/bodyset/nowhere'"), "{s}");
    assert!(s.contains("PathPoint[i]/socket_parent_frame"), "{s}");
}

#[test]
fn unknown_coordinate_socket_is_an_error() {
    let text = SCHEMA.replacen("/jointset/pin/pin_coord_0", "/jointset/pin/nothing", 1);
    let e = import(&text).unwrap_err();
    let s = e.to_string();
    assert!(s.contains("unknown socket '/jointset/pin/nothing'"), "{s}");
    assert!(s.starts_with(&format!(
        "test.osim:{}:",
        line_of(&text, "/jointset/pin/nothing")
    )));
}

#[test]
fn unknown_joint_and_function_types_are_errors() {
    let text = SCHEMA
        .replacen(
            "<PinJoint name=\"pin\">",
            "<EllipsoidJoint name=\"pin\">",
            1,
        )
        .replacen("</PinJoint>", "</EllipsoidJoint>", 1);
    let s = import(&text).unwrap_err().to_string();
    assert!(s.contains("unsupported joint type <EllipsoidJoint>"), "{s}");
    assert!(s.starts_with(&format!("test.osim:{}:", line_of(&text, "<EllipsoidJoint"))));

    let text = SCHEMA
        .replacen(
            "<SimmSpline name=\"function\">",
            "<GCVSpline name=\"function\">",
            1,
        )
        .replacen("</SimmSpline>", "</GCVSpline>", 1);
    let s = import(&text).unwrap_err().to_string();
    assert!(s.contains("unsupported function type <GCVSpline>"), "{s}");
}

#[test]
fn unknown_elements_are_warnings_with_path_and_line() {
    let text = SCHEMA.replacen(
        "<mass>2</mass>",
        "<mass>2</mass><strange_property>1</strange_property>",
        1,
    );
    let r = import(&text).unwrap();
    let w = r
        .warnings
        .iter()
        .find(|w| w.tag == "strange_property")
        .expect("a warning for the unknown element");
    assert_eq!(w.line, line_of(&text, "<strange_property>"));
    assert!(
        w.element.ends_with("Body[b2]/strange_property"),
        "{}",
        w.element
    );
    assert!(paleomech_osim::describe_import(&r).contains("strange_property"));
}

#[test]
fn a_4x_layout_labelled_3x_imports_as_written() {
    // OpenSim 4.6 upgrades by structure: a 4.x layout under an old Version number is unchanged.
    let text = SCHEMA.replacen("Version=\"40600\"", "Version=\"30000\"", 1);
    let r = import(&text).unwrap();
    assert_eq!(r.version, Some(30000));
    assert_eq!(r.model.coordinates.len(), 7);
    assert_eq!(r.model.muscles.len(), 2);
}

/// A small OpenSim 3.x document: ground and two bodies, the joints inside the bodies.
const V3: &str = r#"<?xml version="1.0" encoding="UTF-8"?>
<OpenSimDocument Version="30000">
<Model name="v3">
  <BodySet><objects>
    <Body name="ground"><mass>0</mass><mass_center>0 0 0</mass_center><Joint/></Body>
    <Body name="thigh">
      <mass>2</mass><mass_center>0 -0.2 0</mass_center>
      <inertia_xx>0.1</inertia_xx><inertia_yy>0.01</inertia_yy><inertia_zz>0.1</inertia_zz>
      <inertia_xy>0</inertia_xy><inertia_xz>0</inertia_xz><inertia_yz>0</inertia_yz>
      <Joint>
        <PinJoint name="hip">
          <parent_body>ground</parent_body>
          <location_in_parent>0 1 0</location_in_parent>
          <orientation_in_parent>0 0 0.3</orientation_in_parent>
          <location>0 0.05 0</location>
          <orientation>0 0 0</orientation>
          <CoordinateSet><objects>
            <Coordinate name="hip_flexion"><motion_type>rotational</motion_type><default_value>0.2</default_value><range>-1 1</range></Coordinate>
          </objects></CoordinateSet>
          <reverse>false</reverse>
        </PinJoint>
      </Joint>
    </Body>
  </objects></BodySet>
  <ForceSet><objects>
    <Schutte1993Muscle_Deprecated name="m">
      <GeometryPath><PathPointSet><objects>
        <PathPoint name="o"><location>0.02 0.9 0</location><body>ground</body></PathPoint>
        <PathPoint name="i"><location>0.03 -0.2 0</location><body>thigh</body></PathPoint>
      </objects></PathPointSet></GeometryPath>
      <max_isometric_force>250</max_isometric_force>
      <optimal_fiber_length>0.1</optimal_fiber_length>
      <tendon_slack_length>0.2</tendon_slack_length>
      <pennation_angle_at_optimal>0.1</pennation_angle_at_optimal>
    </Schutte1993Muscle_Deprecated>
  </objects></ForceSet>
</Model>
</OpenSimDocument>
"#;

#[test]
fn opensim_3_documents_are_upgraded_in_memory() {
    let r = import(V3).unwrap();
    assert_eq!(r.version, Some(30000));
    let m = &r.model;
    assert_eq!(m.bodies.len(), 1);
    assert_eq!(m.bodies[0].inertia.col(0).x, 0.1);
    let hip = &m.joints[0];
    assert_eq!(
        (hip.parent.as_str(), hip.child.as_str()),
        ("ground", "thigh")
    );
    assert_eq!(
        hip.parent_offset.translation,
        glam::DVec3::new(0.0, 1.0, 0.0)
    );
    assert_eq!(
        hip.parent_offset.orientation_xyz,
        glam::DVec3::new(0.0, 0.0, 0.3)
    );
    assert_eq!(
        hip.child_offset.translation,
        glam::DVec3::new(0.0, 0.05, 0.0)
    );
    assert_eq!(m.coordinates[0].default, 0.2);
    // The deprecated muscle keeps its path and maximal force.
    assert_eq!(m.muscles.len(), 1);
    assert_eq!(m.muscles[0].fmax, 250.0);
    assert_eq!(m.muscles[0].points[1].body, "thigh");
    assert!(r.warnings.is_empty(), "{:#?}", r.warnings);
}

#[test]
fn errors_in_an_upgraded_3x_document_name_the_original_line() {
    let text = V3.replacen("<reverse>false</reverse>", "<reverse>true</reverse>", 1);
    let s = import(&text).unwrap_err().to_string();
    assert!(s.contains("reverse"), "{s}");
    assert!(
        s.starts_with(&format!("test.osim:{}:", line_of(&text, "<PinJoint"))),
        "{s}"
    );
    let text = V3.replacen("<body>thigh</body>", "<body>shank</body>", 1);
    let s = import(&text).unwrap_err().to_string();
    let line = line_of(&text, "<PathPoint name=\"i\">");
    assert!(s.starts_with(&format!("test.osim:{line}:")), "{s}");
    assert!(s.contains("shank"), "{s}");
}

#[test]
fn element_names_with_double_colons_parse() {
    let text = SCHEMA.replacen(
        "<mass>2</mass>",
        "<mass>2</mass><HuntCrossleyForce::ContactParametersSet name=\"x\"/>",
        1,
    );
    let r = import(&text).unwrap();
    let w = r
        .warnings
        .iter()
        .find(|w| w.tag == "HuntCrossleyForce::ContactParametersSet")
        .expect("a warning naming the element as written");
    assert_eq!(w.line, line_of(&text, "<HuntCrossleyForce::"));
}

#[test]
fn a_function_of_zero_coordinates_must_be_constant() {
    // MultiplierFunction around a Constant (what OpenSim's Scale tool writes) is its constant;
    // a function that reads its argument has no value without a coordinate (OpenSim 4.6 crashes).
    let cj = SCHEMA.find("<CustomJoint").expect("a CustomJoint");
    let at = cj
        + SCHEMA[cj..]
            .find("<coordinates></coordinates>")
            .expect("an axis without coordinates");
    let end = at + SCHEMA[at..].find("</TransformAxis>").unwrap();
    let axis = &SCHEMA[at..end];
    let f0 = axis.find("<Constant").expect("a Constant on the axis");
    let f1 = f0 + axis[f0..].find("</Constant>").unwrap() + "</Constant>".len();
    let with = |f: &str| {
        format!(
            "{}{}{}{}",
            &SCHEMA[..at],
            &axis[..f0],
            f,
            &SCHEMA[at + f1..]
        )
    };
    let scaled = with(
        "<MultiplierFunction name=\"function\"><function><Constant><value>0.25</value></Constant></function><scale>2</scale></MultiplierFunction>",
    );
    let r = import(&scaled).unwrap();
    assert!(r.model.joints.iter().any(|j| {
        j.transform
            .rotations
            .iter()
            .chain(j.transform.translations.iter())
            .any(|a| {
                a.terms.iter().any(|t| {
                    t.function == paleomech_engine::kinematics::CoordinateFunction::Constant(0.5)
                })
            })
    }));
    let spline = with("<SimmSpline name=\"function\"><x>0 1</x><y>0 1</y></SimmSpline>");
    let s = import(&spline).unwrap_err().to_string();
    assert!(
        s.contains("no coordinates but a function that reads its argument"),
        "{s}"
    );
    let line = line_of(&spline, "<TransformAxis name=\"translation2\">");
    assert!(s.starts_with(&format!("test.osim:{line}:")), "{s}");
}

#[test]
fn unknown_wrap_object_reference_is_an_error() {
    let s = import(&SCHEMA.replacen(
        "<wrap_object>wc</wrap_object>",
        "<wrap_object>zz</wrap_object>",
        1,
    ))
    .unwrap_err()
    .to_string();
    assert!(s.contains("unknown wrap_object 'zz'"), "{s}");
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 256, .. ProptestConfig::default() })]

    /// Truncating the document anywhere never panics.
    #[test]
    fn truncated_text_never_panics(cut in 0usize..SCHEMA.len()) {
        let mut cut = cut;
        while !SCHEMA.is_char_boundary(cut) { cut -= 1; }
        let _ = import(&SCHEMA[..cut]);
    }

    /// Replacing a span by arbitrary text (numbers, tags, NaN, names) never panics.
    #[test]
    fn mutated_text_never_panics(
        at in 0usize..SCHEMA.len(),
        len in 0usize..40,
        insert in prop::sample::select(vec![
            "NaN", "inf", "-1e400", "", "<", ">", "</objects>", "<Body name=\"b\">", "0 0",
            "1 2 3 4 5 6 7", "/bodyset/b", "..", "/jointset/pin/pin_coord_0", "x", "\"", "-x",
            "<SimmSpline><x>1 0</x><y>0 0</y></SimmSpline>", "<Constant/>", "true", "maybe",
        ]),
    ) {
        let mut at = at;
        while !SCHEMA.is_char_boundary(at) { at -= 1; }
        let mut end = (at + len).min(SCHEMA.len());
        while !SCHEMA.is_char_boundary(end) { end -= 1; }
        let text = format!("{}{}{}", &SCHEMA[..at], insert, &SCHEMA[end..]);
        let _ = import(&text);
    }
}
