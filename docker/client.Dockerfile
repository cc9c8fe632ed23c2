# Robot client image: dlc_client and dlc_replay without the simulator (no MuJoCo in the binary).
# The key is the server's: mount it read-only with mode 0600.
#   docker build -f docker/client.Dockerfile -t dlc-client .
#   docker run --rm --network host -v "$HOME/.config/dlc:/config/dlc:ro" dlc-client \
#       dlc_client plan --server 127.0.0.1:7600 --motion front_jump --execute dry-run
FROM debian:12-slim
WORKDIR /src
COPY scripts/install_deps.sh scripts/install_deps.sh
RUN ./scripts/install_deps.sh && rm -rf /var/lib/apt/lists/*
COPY . .
RUN cmake -S . -B build -DCMAKE_BUILD_TYPE=Release -DBUILD_TESTING=OFF -DDLC_CLIENT_SIM=OFF \
 && cmake --build build -j "$(nproc)" --target dlc_client dlc_replay \
 && cp build/bin/dlc_client build/bin/dlc_replay /usr/local/bin/
ENV XDG_CONFIG_HOME=/config
CMD ["dlc_client", "--help"]
