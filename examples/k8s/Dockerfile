# The image of sweep-job.yaml: the release binary on Debian bookworm with
# the libraries it loads (MuJoCo; EGL or OSMesa for the overhead camera's
# images; the caption font). The binary is self-contained (the scenes are
# built in, issue 14), so nothing else is copied. From the repository root
# (the binary is copied beside this file: the build context stays small):
#   cargo build --release && cp target/release/beerpong examples/k8s/
#   docker build -t beerpong:latest examples/k8s
FROM debian:bookworm-slim
RUN apt-get update \
 && apt-get install -y --no-install-recommends \
      libmujoco2.2.2 libegl1 libegl-mesa0 libosmesa6 fonts-dejavu-core \
 && rm -rf /var/lib/apt/lists/*
# Rendering is headless: EGL (Mesa's software device without a GPU), else OSMesa.
COPY beerpong /usr/local/bin/beerpong
WORKDIR /results
ENTRYPOINT []
CMD ["beerpong", "--help"]
