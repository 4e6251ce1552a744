//! The JSGF grammar of called shots that the decoder searches: a cup's
//! name in the rack played (or in a re-rack formation) or its number, with
//! the usual words around it ("hit the back left cup"). Only the rack's
//! own names: fewer words to confuse ("back right" is no "third right" in
//! a six-rack).

use crate::brain::call::NUMBER_WORDS;
use crate::brain::names::cup_names;
use crate::layout::{FORMATION_COUNTS, Layout, Rack, formation};

/// Every cup name of `layout`'s rack and of the re-rack formations (none
/// for a random rack), in the dictionary's US spelling, sorted, each once.
pub fn rack_names(layout: Layout) -> Vec<String> {
    let table = layout.table;
    let r = table.cup().rim_radius;
    if layout.rack == Rack::Random {
        return Vec::new();
    }
    let mut racks = vec![layout.spots()];
    racks.extend(FORMATION_COUNTS.iter().filter_map(|&n| formation(table, n)));
    let mut names: Vec<String> = racks
        .iter()
        .filter_map(|spots| cup_names(spots, r))
        .flatten()
        .map(|n| n.replace("centre", "center"))
        .collect();
    names.sort();
    names.dedup();
    names
}

/// The grammar's JSGF text for `layout`.
pub fn jsgf(layout: Layout) -> String {
    let names = rack_names(layout);
    let count = layout.cup_count();
    let numbers = NUMBER_WORDS[..count].join(" | ");
    let by_name = if names.is_empty() {
        String::new()
    } else {
        "<name> | <name> center | ".to_owned()
    };
    let name_rule = if names.is_empty() {
        String::new()
    } else {
        format!("<name> = {};\n", names.join(" | "))
    };
    format!(
        "#JSGF V1.0;\ngrammar calls;\n\
         public <call> = [alexa] [<verb>] [the] <cup> [cup | one] [please];\n\
         <verb> = hit | go for | aim at | throw at | shoot at | sink | try;\n\
         <cup> = {by_name}cup <number> | number <number>;\n\
         {name_rule}<number> = {numbers};\n"
    )
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::layout::Table;

    #[test]
    fn the_grammar_holds_the_rack_s_names_and_its_re_racks_and_no_other() {
        let six = rack_names(Layout::default());
        for n in ["front", "back left", "middle right", "back center", "back"] {
            assert!(six.contains(&n.to_owned()), "{n}: {six:?}");
        }
        assert!(!six.iter().any(|n| n.contains("third")), "{six:?}");
        let g = jsgf(Layout::new(Table::Regulation, Rack::Ten));
        assert!(g.contains("back center left") && g.contains("| nine;"), "{g}");
        assert!(jsgf(Layout::default()).contains("| five;\n"));
        let random = jsgf(Layout::new(Table::Seed, Rack::Random));
        assert!(
            !random.contains("<name>") && random.contains("cup <number>"),
            "{random}"
        );
    }
}
