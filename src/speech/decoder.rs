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

/// The acoustic scale of the lattice posteriors: log-likelihoods are
/// multiplied by it before they are normalised (PocketSphinx's own
/// `-ascale` default is 1/20; see the README, "Calling the shot", for how
/// 1/10 was chosen).
const ASCALE: f32 = 0.1;

/// One word heard, with its posterior.
#[derive(Debug, Clone, PartialEq)]
pub struct Word {
    /// The word, as the dictionary spells its base form.
    pub word: String,
    /// Its share of the lattice's posterior probability over the frames it
    /// spans, against the other words there that are not fillers (0..1).
    pub posterior: f64,
}

/// What a decoder heard in one utterance.
#[derive(Debug, Clone, PartialEq)]
pub struct Hypothesis {
    /// The words, as the grammar spells them.
    pub text: String,
    /// Each word of `text` that is no filler, with its posterior.
    pub words: Vec<Word>,
    /// The least posterior of `words` (0 where there are none): how sure
    /// the decoder is of the word it is least sure of.
    pub confidence: f64,
}

/// A link of the word lattice: the word it carries, the frames it spans
/// (first and last, inclusive), its posterior probability.
struct Link {
    word: String,
    first: i32,
    last: i32,
    posterior: f64,
}

/// A PocketSphinx decoder, owned: freed (with its configuration) on drop.
pub struct Decoder {
    ps: NonNull<sys::ps_decoder_t>,
    /// Words that name nothing: no competition for a word that does.
    fillers: Vec<String>,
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
    /// pronunciations of `dict` and the alternates `variants` (word and
    /// phones: `("back(2)", "B AA K")`), searching the JSGF `grammar`;
    /// `fillers` are the grammar's words that name nothing.
    pub fn new(
        hmm: &Path,
        dict: &Path,
        grammar: &str,
        variants: &[(&str, &str)],
        fillers: &[String],
    ) -> Result<Decoder> {
        for path in [hmm, dict] {
            if !path.exists() {
                return Err(Error::SpeechModelMissing {
                    path: path.to_owned(),
                });
            }
        }
        let (hmm, dict) = (hmm.to_string_lossy(), dict.to_string_lossy());
        // No dither: the recording's floor comes from `wav::with_floor`,
        // seeded. No spectral noise removal: its noise estimate carries
        // over from one utterance to the next, so that a call decoded
        // after another was heard differently from the same call alone.
        let list = [
            "-hmm",
            &hmm,
            "-dict",
            &dict,
            "-samprate",
            "16000",
            "-dither",
            "no",
            "-remove_noise",
            "no",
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
            fillers: fillers.to_vec(),
        };
        for (word, phones) in variants {
            let (w, p) = (c_string(word)?, c_string(phones)?);
            // SAFETY: a live decoder; both strings NUL-terminated and
            // copied by the dictionary. No search is active yet (update 0).
            let code = unsafe { sys::ps_add_word(decoder.ps.as_ptr(), w.as_ptr(), p.as_ptr(), 0) };
            if code < 0 {
                return Err(failed("ps_add_word", code));
            }
        }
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
        // The decoder's front end keeps state from one utterance to the
        // next (after any call the same; after none, or after silence,
        // not), so that a call was heard one way by a fresh decoder and
        // another after a call. Heard twice, the second hearing follows
        // the call itself: what is heard depends on the samples alone.
        self.utterance(samples)?;
        let Some(text) = self.utterance(samples)? else {
            return Ok(None);
        };
        if text.is_empty() {
            return Ok(None);
        }
        // No lattice (none is built where the search ended in no final
        // state): no posterior, so no confidence.
        let links = self.lattice().unwrap_or_default();
        let words: Vec<Word> = self
            .segments()
            .into_iter()
            .filter(|(w, _, _)| !self.fillers.contains(w))
            .map(|(word, first, last)| {
                let posterior = share(&links, &word, first, last, |w| {
                    self.fillers.iter().any(|f| f == w)
                });
                Word { word, posterior }
            })
            .collect();
        let confidence = if words.is_empty() {
            0.0
        } else {
            words.iter().map(|w| w.posterior).fold(1.0, f64::min)
        };
        Ok(Some(Hypothesis {
            text,
            words,
            confidence,
        }))
    }

    /// The last utterance's best path: each word that is not silence,
    /// noise or a null transition, in its base spelling, with its frames.
    fn segments(&self) -> Vec<(String, i32, i32)> {
        let mut out = Vec::new();
        // SAFETY: a live decoder after an utterance; the iterator is the
        // decoder's, walked to its end (which frees it) and not kept.
        let mut seg = unsafe { sys::ps_seg_iter(self.ps.as_ptr()) };
        while !seg.is_null() {
            let (mut first, mut last) = (0, 0);
            // SAFETY: `seg` is a live segment iterator; the word string is
            // the decoder's and copied at once.
            let word = unsafe {
                sys::ps_seg_frames(seg, &mut first, &mut last);
                CStr::from_ptr(sys::ps_seg_word(seg))
                    .to_string_lossy()
                    .into_owned()
            };
            if !is_filler_token(&word) {
                out.push((base_word(&word).to_owned(), first, last));
            }
            // SAFETY: advances (and at the end frees) the live iterator.
            seg = unsafe { sys::ps_seg_next(seg) };
        }
        out
    }

    /// The last utterance's word lattice: its links, each with its
    /// posterior (`None` where the search built no lattice).
    fn lattice(&self) -> Option<Vec<Link>> {
        let ps = self.ps.as_ptr();
        // SAFETY: a live decoder after an utterance; the lattice is owned
        // by its search and valid until the next utterance.
        let dag = unsafe { sys::ps_get_lattice(ps) };
        if dag.is_null() {
            return None;
        }
        // SAFETY: `dag` is live; no language model (a grammar search), the
        // posteriors need the best path first.
        unsafe {
            sys::ps_lattice_bestpath(dag, std::ptr::null_mut(), 1.0, ASCALE);
            sys::ps_lattice_posterior(dag, std::ptr::null_mut(), ASCALE);
        }
        // SAFETY: the decoder's own log-math table.
        let lmath = unsafe { sys::ps_get_logmath(ps) };
        let mut links = Vec::new();
        // SAFETY: a node iterator over the live lattice, walked to its end
        // (which frees it).
        let mut nodes = unsafe { sys::ps_latnode_iter(dag) };
        while !nodes.is_null() {
            // SAFETY: the iterator is live; the node and its word string
            // are the lattice's, copied at once.
            let (node, word) = unsafe {
                let node = sys::ps_latnode_iter_node(nodes);
                let word = CStr::from_ptr(sys::ps_latnode_baseword(dag, node));
                (node, word.to_string_lossy().into_owned())
            };
            // SAFETY: the node's exits, an iterator walked to its end.
            let mut exits = unsafe { sys::ps_latnode_exits(node) };
            while !exits.is_null() {
                // SAFETY: the iterator and its link are live (the lattice's).
                let link = unsafe {
                    let link = sys::ps_latlink_iter_link(exits);
                    let mut first = 0i16;
                    let last = sys::ps_latlink_times(link, &mut first);
                    let post = sys::ps_latlink_prob(dag, link, std::ptr::null_mut());
                    Link {
                        word: word.clone(),
                        first: first as i32,
                        last,
                        posterior: sys::logmath_exp(lmath, post),
                    }
                };
                links.push(link);
                // SAFETY: advances (and at the end frees) the live iterator.
                exits = unsafe { sys::ps_latlink_iter_next(exits) };
            }
            // SAFETY: advances (and at the end frees) the live iterator.
            nodes = unsafe { sys::ps_latnode_iter_next(nodes) };
        }
        Some(links)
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

/// `word`'s share of the posterior mass, frame by frame over
/// `first..=last`, against the lattice's other words that are neither
/// fillers (`is_filler`) nor silence or noise, averaged over the frames
/// (0 where no link spans them).
fn share(links: &[Link], word: &str, first: i32, last: i32, is_filler: impl Fn(&str) -> bool) -> f64 {
    let (mut sum, mut frames) = (0.0, 0);
    for t in first..=last {
        let (mut mine, mut others) = (0.0, 0.0);
        for n in links.iter().filter(|n| n.first <= t && t <= n.last) {
            if n.word == word {
                mine += n.posterior;
            } else if !is_filler(&n.word) && !is_filler_token(&n.word) {
                others += n.posterior;
            }
        }
        if mine + others > 0.0 {
            sum += mine / (mine + others);
            frames += 1;
        }
    }
    if frames == 0 { 0.0 } else { sum / frames as f64 }
}

/// Silence, noise, sentence ends and null transitions: `<sil>`, `[NOISE]`,
/// `(NULL)`.
fn is_filler_token(word: &str) -> bool {
    word.starts_with(['<', '[', '('])
}

/// `word` without its alternate's number: "back(2)" is "back".
fn base_word(word: &str) -> &str {
    word.split('(').next().unwrap_or(word)
}

impl Drop for Decoder {
    fn drop(&mut self) {
        // SAFETY: `self.ps` came from `ps_init` and is freed once, here.
        unsafe { sys::ps_free(self.ps.as_ptr()) };
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn link(word: &str, first: i32, last: i32, posterior: f64) -> Link {
        Link {
            word: word.into(),
            first,
            last,
            posterior,
        }
    }

    #[test]
    fn a_word_s_share_is_against_the_other_names_not_fillers_or_silence() {
        let links = [
            link("third", 10, 19, 0.3),
            link("back", 10, 19, 0.6),
            link("<sil>", 10, 14, 0.1),
            link("the", 15, 19, 0.1),
            link("right", 20, 29, 1.0),
        ];
        let filler = |w: &str| w == "the";
        // third: 0.3 / (0.3 + 0.6) on every frame it spans.
        assert!((share(&links, "third", 10, 19, filler) - 1.0 / 3.0).abs() < 1e-12);
        assert!((share(&links, "back", 10, 19, filler) - 2.0 / 3.0).abs() < 1e-12);
        assert_eq!(share(&links, "right", 20, 29, filler), 1.0);
        // Half its frames alone, half shared evenly with "front".
        let split = [link("left", 0, 9, 0.5), link("front", 5, 9, 0.5)];
        assert!((share(&split, "left", 0, 9, filler) - 0.75).abs() < 1e-12);
        assert_eq!(share(&links, "left", 40, 49, filler), 0.0, "no link there");
        assert_eq!(base_word("back(2)"), "back");
        assert!(is_filler_token("(NULL)") && is_filler_token("[NOISE]") && !is_filler_token("back"));
    }
}
