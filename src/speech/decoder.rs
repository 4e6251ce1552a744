//! The safe wrapper around PocketSphinx: one owned decoder (with its
//! configuration) searching one JSGF grammar. The only `unsafe` of the
//! speech layer lives here.

use super::sys;
use crate::error::{Error, Result};
use std::ffi::{CStr, CString};
use std::path::Path;
use std::ptr::NonNull;

/// The grammar search's name.
const CALLS: &str = "calls";

/// What a decoder heard in one utterance.
#[derive(Debug, Clone, PartialEq)]
pub struct Hypothesis {
    /// The words, as the grammar spells them.
    pub text: String,
    /// The decoder's posterior probability of the words (0..1; its grammar
    /// search reports 1 unless it computed a lattice).
    pub confidence: f64,
}

/// A PocketSphinx decoder, owned: freed (with its configuration) on drop.
pub struct Decoder {
    ps: NonNull<sys::ps_decoder_t>,
}

/// A PocketSphinx call that returned an error code.
fn failed(step: &'static str, code: i32) -> Error {
    Error::SpeechDecoder { step, code }
}

fn c_string(s: &str) -> Result<CString> {
    CString::new(s).map_err(|_| Error::SpeechDecoder {
        step: "a string with a NUL byte",
        code: -1,
    })
}

impl Decoder {
    /// A decoder of 16 kHz speech with the acoustic model in `hmm`, the
    /// pronunciations of `dict`, searching the JSGF `grammar`.
    pub fn new(hmm: &Path, dict: &Path, grammar: &str) -> Result<Decoder> {
        for path in [hmm, dict] {
            if !path.exists() {
                return Err(Error::SpeechModelMissing {
                    path: path.to_owned(),
                });
            }
        }
        let (hmm, dict) = (hmm.to_string_lossy(), dict.to_string_lossy());
        // Wider beams than the defaults: a short call has few frames, and
        // the defaults prune the right word early (measured on espeak-ng).
        let list = [
            "-hmm",
            &hmm,
            "-dict",
            &dict,
            "-samprate",
            "16000",
            "-beam",
            "1e-80",
            "-wbeam",
            "1e-60",
            "-pbeam",
            "1e-80",
            "-dither",
            "yes",
        ];
        let args = list
            .iter()
            .map(|a| c_string(a))
            .collect::<Result<Vec<CString>>>()?;
        let mut argv: Vec<*mut std::os::raw::c_char> = args.iter().map(|a| a.as_ptr().cast_mut()).collect();
        // SAFETY: a null stream turns SphinxBase's logging off; it takes no
        // other pointer.
        unsafe { sys::err_set_logfp(std::ptr::null_mut()) };
        // SAFETY: `ps_args` is a static table; `argv` holds `argv.len()`
        // NUL-terminated strings that outlive the call (parse copies them).
        let config = unsafe {
            sys::cmd_ln_parse_r(
                std::ptr::null_mut(),
                sys::ps_args(),
                argv.len() as i32,
                argv.as_mut_ptr(),
                1,
            )
        };
        let config = NonNull::new(config).ok_or(failed("cmd_ln_parse_r", -1))?;
        // SAFETY: `config` is a valid configuration; `ps_init` takes its own
        // reference to it, so ours is released right after.
        let ps = unsafe { sys::ps_init(config.as_ptr()) };
        // SAFETY: our reference to `config`, taken by `cmd_ln_parse_r`.
        unsafe { sys::cmd_ln_free_r(config.as_ptr()) };
        let decoder = Decoder {
            ps: NonNull::new(ps).ok_or(failed("ps_init", -1))?,
        };
        decoder.add_searches(grammar)?;
        Ok(decoder)
    }

    fn add_searches(&self, grammar: &str) -> Result<()> {
        let (text, calls) = (c_string(grammar)?, c_string(CALLS)?);
        // SAFETY: `self.ps` is a live decoder; the strings are NUL-terminated
        // and outlive the call (the grammar is parsed, not kept).
        let code = unsafe { sys::ps_set_jsgf_string(self.ps.as_ptr(), calls.as_ptr(), text.as_ptr()) };
        if code < 0 {
            return Err(failed("ps_set_jsgf_string", code));
        }
        // SAFETY: as above; the search was just added.
        let code = unsafe { sys::ps_set_search(self.ps.as_ptr(), calls.as_ptr()) };
        if code < 0 {
            return Err(failed("ps_set_search", code));
        }
        Ok(())
    }

    /// Decodes one utterance of 16 kHz mono samples: what it heard, or
    /// `None` where it heard no words of the grammar.
    pub fn decode(&mut self, samples: &[i16]) -> Result<Option<Hypothesis>> {
        let Some(text) = self.utterance(samples)? else {
            return Ok(None);
        };
        // SAFETY: a live decoder; the log-math table is its own.
        let confidence = unsafe {
            sys::logmath_exp(
                sys::ps_get_logmath(self.ps.as_ptr()),
                sys::ps_get_prob(self.ps.as_ptr()),
            )
        };
        Ok((!text.is_empty()).then_some(Hypothesis { text, confidence }))
    }

    /// One utterance through the grammar: the words.
    fn utterance(&mut self, samples: &[i16]) -> Result<Option<String>> {
        let ps = self.ps.as_ptr();
        // SAFETY: `ps` is a live decoder owned by `self` (borrowed mutably).
        let code = unsafe { sys::ps_start_utt(ps) };
        if code < 0 {
            return Err(failed("ps_start_utt", code));
        }
        // SAFETY: `samples` is valid for `samples.len()` reads; no search
        // flag, full utterance.
        let code = unsafe { sys::ps_process_raw(ps, samples.as_ptr(), samples.len(), 0, 1) };
        // SAFETY: ends the utterance started above (also after an error).
        let end = unsafe { sys::ps_end_utt(ps) };
        if code < 0 || end < 0 {
            return Err(failed("ps_process_raw", code.min(end)));
        }
        let mut score = 0;
        // SAFETY: the hypothesis is owned by the decoder and valid until its
        // next call; it is copied at once.
        let hyp = unsafe { sys::ps_get_hyp(ps, &mut score) };
        if hyp.is_null() {
            return Ok(None);
        }
        // SAFETY: non-null, NUL-terminated (PocketSphinx's own string).
        let text = unsafe { CStr::from_ptr(hyp) }.to_string_lossy().trim().to_owned();
        Ok(Some(text))
    }
}

impl Drop for Decoder {
    fn drop(&mut self) {
        // SAFETY: `self.ps` came from `ps_init` and is freed once, here.
        unsafe { sys::ps_free(self.ps.as_ptr()) };
    }
}
