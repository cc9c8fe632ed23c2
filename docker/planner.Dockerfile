# Planner image: builds the planner tools on Debian 12 with the same install script as ./dlc.
#   docker build -f docker/planner.Dockerfile -t dlc-planner .
#   docker run --rm dlc-planner dlc_plan --motion front_jump --x 0.6
FROM debian:12-slim
WORKDIR /src
COPY scripts/install_deps.sh scripts/install_deps.sh
RUN ./scripts/install_deps.sh && rm -rf /var/lib/apt/lists/*
COPY . .
RUN ./dlc build && cp build/bin/dlc_* /usr/local/bin/
ENV DLC_DATA_DIR=/src/library_data
CMD ["dlc_demo", "--out", "/tmp/out"]  # plans and simulates the demo set
