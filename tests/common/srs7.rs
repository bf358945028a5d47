//! A seven-joint arm written out as URDF text, so that the seven-joint paths are tested
//! without a download.

/// A seven-joint S-R-S arm: shoulder (z, y, z), elbow (y), wrist (z, y, z), a flange 5 cm out.
pub fn urdf() -> String {
    let joints = [("z", 0.34), ("y", 0.0), ("z", 0.40), ("y", 0.0), ("z", 0.40), ("y", 0.0), ("z", 0.126)];
    let link = |name: &str| {
        format!(
            "<link name=\"{name}\"><inertial><origin xyz=\"0 0 0.05\" rpy=\"0 0 0\"/><mass value=\"2.0\"/>\
             <inertia ixx=\"0.02\" ixy=\"0\" ixz=\"0\" iyy=\"0.02\" iyz=\"0\" izz=\"0.01\"/></inertial></link>"
        )
    };
    let mut text = String::from("<robot name=\"srs7\">");
    text += &link("base");
    let mut parent = "base".to_string();
    for (i, (axis, z)) in joints.iter().enumerate() {
        let child = format!("link{}", i + 1);
        text += &link(&child);
        let axis = if *axis == "z" { "0 0 1" } else { "0 1 0" };
        text += &format!(
            "<joint name=\"j{}\" type=\"revolute\"><parent link=\"{parent}\"/><child link=\"{child}\"/>\
             <origin xyz=\"0 0 {z}\" rpy=\"0 0 0\"/><axis xyz=\"{axis}\"/>\
             <limit lower=\"-2.9\" upper=\"2.9\" effort=\"100\" velocity=\"2\"/></joint>",
            i + 1
        );
        parent = child;
    }
    text += "<link name=\"flange\"/><joint name=\"flange_joint\" type=\"fixed\"><parent link=\"link7\"/>\
             <child link=\"flange\"/><origin xyz=\"0 0 0.05\" rpy=\"0 0 0\"/></joint></robot>";
    text
}
