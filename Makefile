# beerpong — the two commands of the README, plus a few helpers.
.PHONY: demo test lint bench setup record slurm-e2e

CARGO ?= cargo

setup:
	@bash .ci/setup

# The main job: describe the scene, then one full episode (detect, pick,
# throw into a cup, score) with a video of it in beerpong.mp4.
demo: setup
	$(CARGO) build --release
	./target/release/beerpong info
	./target/release/beerpong play --seed 1 --target 4 --video beerpong.mp4

# The full test suite (release build: the physics tests step a lot).
test: setup
	$(CARGO) test --release

# The Slurm examples on a real single-node cluster (as root; CI runs it).
slurm-e2e: setup
	bash .ci/slurm-e2e

lint: setup
	$(CARGO) fmt --check
	$(CARGO) clippy --release --all-targets -- -D warnings
	RUSTDOCFLAGS="-D warnings" $(CARGO) doc --release --no-deps

# Benchmarks (not tests): see README, "Performance".
bench: setup
	benches/step_speed.sh mjcf/scene.xml 20000 7
	benches/throughput.sh 10
	$(CARGO) bench -q --bench noise -- 5

# Re-records the regression trajectories in tests/data/ (when behaviour
# changes on purpose): seed ball at cups 0, 3, 5; ping-pong ball at 0, 1, 2.
record: setup
	$(CARGO) build --release
	./target/release/beerpong play --seed 101 --target 0 --ball seed --trajectory tests/data/seed_s101_cup0.csv
	./target/release/beerpong play --seed 102 --target 3 --ball seed --trajectory tests/data/seed_s102_cup3.csv
	./target/release/beerpong play --seed 103 --target 5 --ball seed --trajectory tests/data/seed_s103_cup5.csv
	./target/release/beerpong play --seed 104 --target 0 --ball pingpong --trajectory tests/data/pingpong_s104_cup0.csv
	./target/release/beerpong play --seed 105 --target 1 --ball pingpong --trajectory tests/data/pingpong_s105_cup1.csv
	./target/release/beerpong play --seed 106 --target 2 --ball pingpong --trajectory tests/data/pingpong_s106_cup2.csv
