//! Every plant a script can name, registered in one place: one line each.
//! The first is the default.

use gtt_sim::aircraft::plant::PlantEntry;
use gtt_sim::located::{Quote, did_you_mean};

/// The registry.
pub const PLANTS: [PlantEntry; 3] = [
    gtt_jsbsim::plant::PLANT,
    gtt_sim::aircraft::plant::KINEMATIC,
    gtt_sim::aircraft::plant::IDEAL,
];

/// The registered names, in registry order.
pub fn names() -> Vec<&'static str> {
    PLANTS.iter().map(|p| p.name).collect()
}

/// The plant called `name`, or what to say: the names there are and the
/// nearest one.
pub fn find(name: &str) -> Result<&'static PlantEntry, String> {
    PLANTS.iter().find(|p| p.name == name).ok_or_else(|| {
        let nearest = did_you_mean(name, PLANTS.iter().map(|p| p.name), Quote::Value);
        format!(
            "{name:?} is not a plant{nearest}; the plants are {}",
            names().join(", ")
        )
    })
}

/// The plant a script flies: `--plant`, else the script's `plant`, else the
/// default. The script's own `plant` must name a plant even when `--plant`
/// overrides it: a typo there would otherwise lie unseen until the script
/// is flown without the flag.
pub fn chosen(flag: Option<&str>, script: Option<&str>) -> Result<&'static PlantEntry, String> {
    let from_script = script.map(find).transpose()?;
    match flag {
        Some(n) => find(n),
        None => Ok(from_script.unwrap_or(&PLANTS[0])),
    }
}

/// `--help` text listing the plants.
pub fn help() -> String {
    PLANTS
        .iter()
        .map(|p| format!("  {:<10} {}", p.name, p.about))
        .collect::<Vec<_>>()
        .join("\n")
}

#[cfg(test)]
mod tests {
    use super::*;

    /// `--plant` overrides the script's plant, but a script's plant that is
    /// no plant is refused even then.
    #[test]
    fn the_flag_overrides_a_plant_but_not_a_typo() {
        assert_eq!(
            chosen(Some("ideal"), Some("kinematic")).unwrap().name,
            "ideal"
        );
        assert_eq!(chosen(None, Some("kinematic")).unwrap().name, "kinematic");
        assert_eq!(chosen(None, None).unwrap().name, "jsbsim");
        let e = chosen(Some("kinematic"), Some("warp")).err().unwrap();
        assert!(e.contains("\"warp\" is not a plant"), "{e}");
    }

    #[test]
    fn a_plant_is_found_by_name_or_a_near_one_is_named() {
        assert_eq!(names(), ["jsbsim", "kinematic", "ideal"]);
        assert_eq!(find("ideal").map(|p| p.name), Ok("ideal"));
        let e = find("kinematc").map(|p| p.name).unwrap_err();
        assert!(e.contains("did you mean \"kinematic\"?"), "{e}");
        assert!(
            e.ends_with("the plants are jsbsim, kinematic, ideal"),
            "{e}"
        );
        // --plant wins over the script's, which wins over the default.
        assert_eq!(
            chosen(Some("ideal"), Some("kinematic")).map(|p| p.name),
            Ok("ideal")
        );
        assert_eq!(
            chosen(None, Some("kinematic")).map(|p| p.name),
            Ok("kinematic")
        );
        assert_eq!(chosen(None, None).map(|p| p.name), Ok("jsbsim"));
        assert_eq!(help().lines().count(), PLANTS.len());
    }
}
