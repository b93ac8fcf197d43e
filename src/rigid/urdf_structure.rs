//! Where well-formed XML breaks the structure of a URDF.
//!
//! `urdf-rs` reads the XML through serde, whose messages ("duplicate field `mass`", "missing
//! field `parent`", "unknown variant `boe`") name the field but not the element or line.
//! [`check`] goes over the elements (from [`super::xml_check`]) with the rules of the URDF XML
//! specification (Open Robotics, wiki.ros.org/urdf/XML: link, joint, inertial, visual,
//! collision, geometry) and names the first element that breaks one.

/// An element: its name, the line of its start tag, its parent (index into the list) and its
/// attributes as written.
pub struct Node<'a> {
    /// Tag name.
    pub name: &'a str,
    /// 1-based line of the start tag.
    pub line: usize,
    /// Index of the parent element, `None` for the root.
    pub parent: Option<usize>,
    /// Attributes, key and value.
    pub attributes: Vec<(&'a str, &'a str)>,
}

/// Children a parent may have at most once (URDF XML specification).
const SINGLE: [(&str, &[&str]); 6] = [
    ("link", &["inertial"]),
    ("inertial", &["origin", "mass", "inertia"]),
    ("visual", &["origin", "geometry", "material"]),
    ("collision", &["origin", "geometry"]),
    (
        "joint",
        &[
            "origin",
            "parent",
            "child",
            "axis",
            "limit",
            "dynamics",
            "calibration",
            "mimic",
            "safety_controller",
        ],
    ),
    ("material", &["color", "texture"]),
];

/// Children a parent must have.
const REQUIRED_CHILDREN: [(&str, &[&str]); 4] = [
    ("inertial", &["mass", "inertia"]),
    ("joint", &["parent", "child"]),
    ("visual", &["geometry"]),
    ("collision", &["geometry"]),
];

/// Attributes an element must have (`robot`'s name is required too).
const REQUIRED_ATTRIBUTES: [(&str, &[&str]); 12] = [
    ("robot", &["name"]),
    ("link", &["name"]),
    ("joint", &["name", "type"]),
    ("mass", &["value"]),
    ("inertia", &["ixx", "ixy", "ixz", "iyy", "iyz", "izz"]),
    ("parent", &["link"]),
    ("child", &["link"]),
    ("box", &["size"]),
    ("cylinder", &["radius", "length"]),
    ("capsule", &["radius", "length"]),
    ("sphere", &["radius"]),
    ("mesh", &["filename"]),
];

const JOINT_TYPES: [&str; 7] = [
    "revolute",
    "continuous",
    "prismatic",
    "fixed",
    "floating",
    "planar",
    "spherical",
];

const GEOMETRIES: [&str; 5] = ["box", "cylinder", "capsule", "sphere", "mesh"];

/// The first break of the URDF structure among `nodes`, as "line N: what".
pub fn check(nodes: &[Node<'_>]) -> Option<String> {
    for (k, n) in nodes.iter().enumerate() {
        let parent = n.parent.map(|p| &nodes[p]);
        // Elements of a `robot` that name a link, joint or material: the parent's context.
        let under = |p: &str| parent.is_some_and(|q| q.name == p);
        let children = || nodes.iter().filter(move |c| c.parent == Some(k));
        if let Some(&(_, single)) = SINGLE
            .iter()
            .find(|(p, _)| *p == n.name && (n.name != "material" || !under("robot")))
        {
            for name in single {
                let mut same = children().filter(|c| c.name == *name);
                if let (Some(first), Some(second)) = (same.next(), same.next()) {
                    return Some(format!(
                        "line {}: <{}> (line {}) has a second <{name}> (the first at line {})",
                        second.line, n.name, n.line, first.line
                    ));
                }
            }
        }
        if let Some(&(_, required)) = REQUIRED_CHILDREN.iter().find(|(p, _)| *p == n.name) {
            if let Some(missing) = required.iter().find(|r| !children().any(|c| c.name == **r)) {
                return Some(format!("line {}: <{}> has no <{missing}>", n.line, n.name));
            }
        }
        let required = REQUIRED_ATTRIBUTES.iter().find(|(e, _)| *e == n.name);
        // <material> and <robot> names are plain; <parent>/<child> only inside a joint.
        let applies = match n.name {
            "parent" | "child" => under("joint"),
            "box" | "cylinder" | "capsule" | "sphere" | "mesh" => under("geometry"),
            _ => true,
        };
        if let (Some(&(_, attrs)), true) = (required, applies) {
            if let Some(missing) = attrs
                .iter()
                .find(|a| !n.attributes.iter().any(|(k, _)| k == *a))
            {
                return Some(format!(
                    "line {}: <{}> has no attribute `{missing}`",
                    n.line, n.name
                ));
            }
        }
        if n.name == "joint" {
            if let Some((_, t)) = n.attributes.iter().find(|(k, _)| *k == "type") {
                if !JOINT_TYPES.contains(t) {
                    return Some(format!(
                        "line {}: <joint> type \"{t}\" is not one of {}",
                        n.line,
                        JOINT_TYPES.join(", ")
                    ));
                }
            }
        }
        if n.name == "geometry" {
            let mut shapes = children();
            match (shapes.next(), shapes.next()) {
                (None, _) => {
                    return Some(format!("line {}: <geometry> has no shape", n.line));
                }
                (Some(s), _) if !GEOMETRIES.contains(&s.name) => {
                    return Some(format!(
                        "line {}: <{}> is not a URDF geometry (one of {})",
                        s.line,
                        s.name,
                        GEOMETRIES.join(", ")
                    ));
                }
                (Some(_), Some(second)) => {
                    return Some(format!(
                        "line {}: <geometry> (line {}) has a second shape <{}>",
                        second.line, n.line, second.name
                    ));
                }
                _ => {}
            }
        }
    }
    None
}

#[cfg(test)]
mod tests {
    use crate::rigid::xml_check::locate_urdf_structure_error as at;

    #[test]
    fn each_break_of_the_structure_is_named_with_its_line() {
        let link = |inner: &str| {
            format!("<robot name=\"r\">\n<link name=\"a\">\n{inner}\n</link>\n</robot>")
        };
        let cases = [
            (
                link("<inertial><mass value=\"1\"/>\n<mass value=\"2\"/><inertia ixx=\"1\" ixy=\"0\" ixz=\"0\" iyy=\"1\" iyz=\"0\" izz=\"1\"/></inertial>"),
                "line 4: <inertial> (line 3) has a second <mass>",
            ),
            (
                link("<inertial><inertia ixx=\"1\" ixy=\"0\" ixz=\"0\" iyy=\"1\" iyz=\"0\" izz=\"1\"/></inertial>"),
                "line 3: <inertial> has no <mass>",
            ),
            (
                link("<visual><geometry><boe size=\"1 1 1\"/></geometry></visual>"),
                "line 3: <boe> is not a URDF geometry",
            ),
            (
                link("<visual><geometry><box size=\"1 1 1\"/>\n<box size=\"1 1 1\"/></geometry></visual>"),
                "line 4: <geometry> (line 3) has a second shape <box>",
            ),
            (
                link("<collision><geometry><sphere/></geometry></collision>"),
                "line 3: <sphere> has no attribute `radius`",
            ),
            (
                "<robot name=\"r\">\n<link name=\"a\"/>\n<joint name=\"j\" type=\"fixedx\">\n<parent link=\"a\"/><child link=\"a\"/></joint>\n</robot>".to_string(),
                "line 3: <joint> type \"fixedx\" is not one of",
            ),
            (
                "<robot name=\"r\">\n<link name=\"a\"/>\n<joint name=\"j\" type=\"fixed\">\n<child link=\"a\"/></joint>\n</robot>".to_string(),
                "line 3: <joint> has no <parent>",
            ),
        ];
        for (text, want) in cases {
            let got = at(&text).unwrap_or_default();
            assert!(got.starts_with(want), "{text}: {got}");
        }
    }
}
