//! A called shot: a free sentence ("hit the back left cup", "go for the
//! front one", "cup 3") read for the cup it names, by name
//! ([`crate::brain::names`]) or by number (0 = the apex).

use crate::error::{Error, Result};

/// Words a call may hold that name nothing.
pub const FILLERS: &[&str] = &[
    "a", "alexa", "aim", "and", "at", "cup", "for", "get", "go", "hit", "in", "into", "it", "lets", "let",
    "me", "now", "number", "of", "on", "one", "please", "robot", "row", "s", "shoot", "sink", "take", "that",
    "the", "throw", "to", "try", "with",
];

/// Number words a call may name a cup by (0 = the apex).
pub const NUMBER_WORDS: [&str; 10] = [
    "zero", "one", "two", "three", "four", "five", "six", "seven", "eight", "nine",
];

/// The call's words: lower case, letters and digits only, US spelling of
/// "centre" taken as the British.
pub fn words(text: &str) -> Vec<String> {
    text.to_lowercase()
        .split(|c: char| !c.is_ascii_alphanumeric())
        .filter(|w| !w.is_empty())
        .map(|w| {
            if w == "center" {
                "centre".to_owned()
            } else {
                w.to_owned()
            }
        })
        .collect()
}

/// The phrases that name each cup: its name, "middle" for "centre", and a
/// lone cup's row with "centre" ("back centre" for the line's "back").
fn phrases(names: &[String]) -> Vec<(usize, Vec<String>)> {
    let mut out = Vec::new();
    for (k, name) in names.iter().enumerate() {
        let w = words(name);
        let middle: Vec<String> = w.iter().map(|x| x.replace("centre", "middle")).collect();
        let mut alone = w.clone();
        alone.push("centre".into());
        for p in [w.clone(), middle, alone] {
            if !out.contains(&(k, p.clone())) {
                out.push((k, p));
            }
        }
    }
    // Longest first: "back centre left" before "back".
    out.sort_by_key(|(_, p)| std::cmp::Reverse(p.len()));
    out
}

/// The cup `text` names in a rack of `count` cups named `names` (empty:
/// numbers only). Errors: a call that names no cup (with the words not
/// understood and the names there are), one that names two cups, a number
/// beyond the rack.
pub fn parse_call(text: &str, names: &[String], count: usize) -> Result<usize> {
    let w = words(text);
    let mut used = vec![false; w.len()];
    let mut cups: Vec<usize> = Vec::new();
    for (k, p) in phrases(names) {
        for at in 0..w.len().saturating_sub(p.len() - 1) {
            if !used[at..at + p.len()].iter().any(|&u| u) && w[at..at + p.len()] == p[..] {
                used[at..at + p.len()].iter_mut().for_each(|u| *u = true);
                cups.push(k);
            }
        }
    }
    let named = !cups.is_empty();
    let filler = |i: usize| FILLERS.contains(&w[i].as_str());
    for at in 0..w.len() {
        if used[at] {
            continue;
        }
        let after_cup = at > 0 && matches!(w[at - 1].as_str(), "cup" | "number");
        let word = NUMBER_WORDS.iter().position(|n| *n == w[at]);
        // "one" is a filler too ("the front one"): a number word names a
        // cup after "cup" or "number", or said alone.
        let alone = !named && (0..w.len()).all(|i| i == at || filler(i));
        let number = match (w[at].parse::<usize>(), word) {
            (Ok(n), _) => Some(n),
            (_, Some(n)) if after_cup || alone => Some(n),
            _ => None,
        };
        if let Some(n) = number {
            if n >= count {
                return Err(Error::UnknownCup { cup: n, count });
            }
            used[at] = true;
            cups.push(n);
        }
    }
    cups.sort_unstable();
    cups.dedup();
    // Any word left over is not understood, even beside a name: "back
    // centre left" in a six-rack is no cup, not the back centre.
    let unknown: Vec<String> = (0..w.len())
        .filter(|&i| !used[i] && !filler(i))
        .map(|i| w[i].clone())
        .collect();
    match cups[..] {
        [cup] if unknown.is_empty() => Ok(cup),
        [] | [_] => Err(Error::CallNotUnderstood {
            text: text.to_owned(),
            unknown,
            names: names.to_vec(),
            count,
        }),
        _ => Err(Error::CallAmbiguous {
            text: text.to_owned(),
            cups,
        }),
    }
}

/// Every word a call of a rack named `names` may hold: for a speech
/// grammar's vocabulary.
pub fn vocabulary<'a>(names: impl IntoIterator<Item = &'a String>) -> Vec<String> {
    let mut v: Vec<String> = names.into_iter().flat_map(|n| words(n)).collect();
    v.extend(FILLERS.iter().chain(&NUMBER_WORDS).map(|s| s.to_string()));
    v.extend(["centre", "middle"].map(String::from));
    v.sort();
    v.dedup();
    v
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::brain::names::cup_names;
    use crate::layout::{Layout, Rack, Table};

    fn rack(r: Rack) -> Vec<String> {
        let l = Layout::new(Table::Seed, r);
        cup_names(&l.spots(), Table::Seed.cup().rim_radius).unwrap()
    }

    #[test]
    fn every_name_of_both_racks_names_its_cup_alone_and_in_a_sentence() {
        for r in [Rack::Six, Rack::Ten] {
            let names = rack(r);
            for (k, name) in names.iter().enumerate() {
                assert_eq!(parse_call(name, &names, names.len()).unwrap(), k, "{name}");
                let said = format!("Alexa, hit the {} cup!", name.to_uppercase());
                assert_eq!(parse_call(&said, &names, names.len()).unwrap(), k, "{said}");
                let us = format!("go for the {} one", name.replace("centre", "center"));
                assert_eq!(parse_call(&us, &names, names.len()).unwrap(), k, "{us}");
            }
        }
    }

    #[test]
    fn sentences_numbers_and_synonyms() {
        let six = rack(Rack::Six);
        let call = |t: &str| parse_call(t, &six, 6);
        assert_eq!(call("hit the back left cup").unwrap(), 5);
        assert_eq!(call("go for the front one").unwrap(), 0);
        assert_eq!(call("back middle").unwrap(), 4);
        assert_eq!(call("cup 3").unwrap(), 3);
        assert_eq!(call("3").unwrap(), 3);
        assert_eq!(call("cup three please").unwrap(), 3);
        assert_eq!(call("one").unwrap(), 1);
        assert_eq!(call("the back left one, cup five").unwrap(), 5);
        // A rack without names: numbers only.
        assert_eq!(parse_call("number four", &[], 6).unwrap(), 4);
        let ten = rack(Rack::Ten);
        assert_eq!(parse_call("back centre left", &ten, 10).unwrap(), 8);
        assert_eq!(parse_call("cup nine", &ten, 10).unwrap(), 9);
    }

    #[test]
    fn nonsense_two_cups_and_numbers_beyond_the_rack_are_errors() {
        let six = rack(Rack::Six);
        match parse_call("hit the banana cup", &six, 6) {
            Err(Error::CallNotUnderstood { unknown, names, .. }) => {
                assert_eq!(unknown, ["banana"]);
                assert_eq!(names, six);
            }
            other => panic!("{other:?}"),
        }
        // A row alone where the row holds three: not a cup.
        match parse_call("the back", &six, 6) {
            Err(Error::CallNotUnderstood { unknown, .. }) => assert_eq!(unknown, ["back"]),
            other => panic!("{other:?}"),
        }
        assert!(matches!(
            parse_call("", &six, 6),
            Err(Error::CallNotUnderstood { .. })
        ));
        assert!(matches!(
            parse_call("the front one", &[], 6),
            Err(Error::CallNotUnderstood { .. })
        ));
        match parse_call("front or back left", &six, 6) {
            Err(Error::CallAmbiguous { cups, .. }) => assert_eq!(cups, [0, 5]),
            other => panic!("{other:?}"),
        }
        assert!(matches!(
            parse_call("cup 6", &six, 6),
            Err(Error::UnknownCup { cup: 6, count: 6 })
        ));
        let msg = parse_call("hit the banana cup", &six, 6).unwrap_err().to_string();
        assert!(msg.contains("banana") && msg.contains("back left"), "{msg}");
    }
}
