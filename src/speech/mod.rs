//! Called shots by voice, offline: a WAV file ([`wav`]) decoded by CMU
//! PocketSphinx (Debian's `libpocketsphinx-dev`, its US English model from
//! `pocketsphinx-en-us`) through a grammar of the calls ([`grammar`]),
//! behind a safe wrapper ([`decoder`]; the raw bindings: `sys`).

#[allow(unsafe_code)]
pub mod decoder;
pub mod grammar;
#[allow(unsafe_code)]
mod sys;
pub mod wav;

use crate::error::{Error, Result};
use crate::layout::Layout;
use serde::Serialize;
use std::path::{Path, PathBuf};

/// Where Debian's `pocketsphinx-en-us` puts the model.
const MODEL_DIR: &str = "/usr/share/pocketsphinx/model/en-us";

/// The peak below which a recording is silence: −50 dB of full scale.
const SILENCE_PEAK: u16 = 104;

/// The least confidence (the least posterior of a call's words that are no
/// fillers, `decoder::Hypothesis`) at which a call names its cup: a word
/// heard must be more likely than all the other names' words heard in its
/// place together. Below it the call is not understood.
pub const MIN_CONFIDENCE: f64 = 0.5;

/// Alternate pronunciations added to the dictionary's: the open vowel of
/// "back" ([bak], as espeak-ng and northern English speakers say it) and
/// of "front", which the model hears as AA rather than AE and AH.
const VARIANTS: [(&str, &str); 2] = [("back(2)", "B AA K"), ("front(2)", "F R AA N T")];

/// What was heard in a call.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Heard {
    /// The words recognised.
    pub text: String,
    /// The cup they name in the rack, if they name one.
    pub cup: Option<usize>,
    /// How sure the decoder is of the words (0..1): the least posterior of
    /// those that are no fillers; below [`MIN_CONFIDENCE`] `cup` is `None`.
    pub confidence: f64,
}

/// A decoder of called shots.
pub struct Listener {
    decoder: decoder::Decoder,
}

impl Listener {
    /// The listener for calls in `layout`'s rack, with Debian's model
    /// (`BEERPONG_SPEECH_MODEL` names another folder holding `en-us/` and
    /// `cmudict-en-us.dict`).
    pub fn new(layout: Layout) -> Result<Listener> {
        let dir =
            std::env::var_os("BEERPONG_SPEECH_MODEL").map_or_else(|| PathBuf::from(MODEL_DIR), PathBuf::from);
        let (hmm, dict) = (dir.join("en-us"), dir.join("cmudict-en-us.dict"));
        let fillers: Vec<String> = crate::brain::call::FILLERS
            .iter()
            .filter(|w| !crate::brain::call::NUMBER_WORDS.contains(w))
            .map(|w| w.to_string())
            .collect();
        let decoder = decoder::Decoder::new(&hmm, &dict, &grammar::jsgf(layout), &VARIANTS, &fillers)?;
        Ok(Listener { decoder })
    }

    /// The words heard in `path` (`Error::NothingHeard` where none were).
    pub fn words(&mut self, path: &Path) -> Result<decoder::Hypothesis> {
        let samples = wav::read_16k(path)?;
        // A recording without a sound above the floor holds no call: the
        // grammar would force words onto its dither.
        let peak = samples.iter().map(|s| s.unsigned_abs()).max().unwrap_or(0);
        if peak < SILENCE_PEAK {
            return Err(Error::NothingHeard {
                path: path.to_owned(),
            });
        }
        self.decoder
            .decode(&wav::with_floor(&samples))?
            .ok_or_else(|| Error::NothingHeard {
                path: path.to_owned(),
            })
    }

    /// What `path` calls in a rack of `count` cups named `names`: no cup
    /// where the words name none, or where the decoder is less sure of
    /// them than [`MIN_CONFIDENCE`].
    pub fn listen(&mut self, path: &Path, names: &[String], count: usize) -> Result<Heard> {
        let h = self.words(path)?;
        let cup = crate::brain::call::parse_call(&h.text, names, count)
            .ok()
            .filter(|_| h.confidence >= MIN_CONFIDENCE);
        Ok(Heard {
            text: h.text,
            cup,
            confidence: h.confidence,
        })
    }
}
