# beerpong — the two commands of the README, plus a few helpers.
.PHONY: demo test lint bench setup

CARGO ?= cargo

setup:
	@bash .ci/setup

# The main job: describe the scene, then run a short physics episode.
demo: setup
	$(CARGO) build --release
	./target/release/beerpong info
	./target/release/beerpong simulate

# The full test suite (release build: the physics tests step a lot).
test: setup
	$(CARGO) test --release

lint: setup
	$(CARGO) fmt --check
	$(CARGO) clippy --release --all-targets -- -D warnings

# Benchmarks (not tests): see README, "Performance".
bench: setup
	benches/step_speed.sh mjcf/scene.xml 20000 7
