//! The JSGF grammar of called shots that the decoder searches: a cup's
//! name or its number, with the usual words around it ("hit the back left
//! cup"). The names are those of both racks and of the re-rack formations,
//! whichever rack is played: a name of the other rack ("third right" to a
//! six-rack) is then heard as itself and read as no cup of this one, where
//! a grammar of this rack's names alone forces it onto one of them (of the
//! ten-rack's own names spoken by espeak-ng to a six-rack grammar, nearly
//! all were heard as a six-rack cup).

use crate::brain::call::NUMBER_WORDS;
use crate::brain::names::cup_names;
use crate::layout::{FORMATION_COUNTS, Layout, Rack, formation};

/// Every cup name of the six- and ten-racks and of the re-rack formations
/// on `layout`'s table (none for a random rack), in the dictionary's US
/// spelling, sorted, each once.
pub fn rack_names(layout: Layout) -> Vec<String> {
    let table = layout.table;
    let r = table.cup().rim_radius;
    if layout.rack == Rack::Random {
        return Vec::new();
    }
    let mut racks = vec![
        Layout::new(table, Rack::Six).spots(),
        Layout::new(table, Rack::Ten).spots(),
    ];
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
    fn the_grammar_holds_both_racks_names_and_the_re_racks() {
        let six = rack_names(Layout::default());
        for n in [
            "front",
            "back left",
            "middle right",
            "back center",
            "back",
            "third right",
        ] {
            assert!(six.contains(&n.to_owned()), "{n}: {six:?}");
        }
        assert_eq!(six, rack_names(Layout::new(Table::Seed, Rack::Ten)));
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
