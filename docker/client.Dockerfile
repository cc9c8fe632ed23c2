# Robot client image: dlc_client and dlc_replay from the robot-only build (DLC_ROBOT_ONLY: no
# planner, simulator, Eigen or MuJoCo); the image that runs them holds those two programs and their
# runtime libraries only.
# The key is the server's: mount it read-only with mode 0600.
#   docker build -f docker/client.Dockerfile -t dlc-client .
#   docker run --rm --network host -v "$HOME/.config/dlc:/config/dlc:ro" dlc-client \
#       dlc_client plan --server 127.0.0.1:7600 --motion front_jump --execute dry-run
FROM debian:12-slim AS build
WORKDIR /src
COPY scripts/install_deps.sh scripts/install_deps.sh
RUN ./scripts/install_deps.sh --robot && rm -rf /var/lib/apt/lists/*
COPY . .
RUN cmake -S . -B build -DCMAKE_BUILD_TYPE=Release -DDLC_ROBOT_ONLY=ON \
 && cmake --build build -j "$(nproc)" --target dlc_client dlc_replay

FROM debian:12-slim
RUN apt-get update -qq \
 && apt-get install -y -qq --no-install-recommends libstdc++6 libsodium23 libprotobuf32 \
 && rm -rf /var/lib/apt/lists/*
COPY --from=build /src/build/bin/dlc_client /src/build/bin/dlc_replay /usr/local/bin/
ENV XDG_CONFIG_HOME=/config
CMD ["dlc_client", "--help"]
