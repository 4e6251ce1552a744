//! Called shots by voice, offline: a WAV file ([`wav`]) decoded by CMU
//! PocketSphinx (Debian's `libpocketsphinx-dev`, its US English model from
//! `pocketsphinx-en-us`) through a grammar of the calls ([`grammar`]),
//! behind a safe wrapper ([`decoder`]; the raw bindings: [`sys`]).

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

/// What was heard in a call.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Heard {
    /// The words recognised.
    pub text: String,
    /// The cup they name in the rack, if they name one.
    pub cup: Option<usize>,
    /// The decoder's posterior probability of the words (0..1).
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
        let decoder = decoder::Decoder::new(&hmm, &dict, &grammar::jsgf(layout))?;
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
        self.decoder.decode(&samples)?.ok_or_else(|| Error::NothingHeard {
            path: path.to_owned(),
        })
    }

    /// What `path` calls in a rack of `count` cups named `names`.
    pub fn listen(&mut self, path: &Path, names: &[String], count: usize) -> Result<Heard> {
        let h = self.words(path)?;
        let cup = crate::brain::call::parse_call(&h.text, names, count).ok();
        Ok(Heard {
            text: h.text,
            cup,
            confidence: h.confidence,
        })
    }
}
