# Plan server image: dlc_server on UDP 7600. The key is created in /config on first start (the
# default key path, $XDG_CONFIG_HOME/dlc/psk.key); mount a volume there to keep it and to hand it
# to the robot. The image that runs it holds dlc_server, dlc_client (for status), the shipped data
# and the runtime libraries only.
#   docker build -f docker/server.Dockerfile -t dlc-server .
#   docker run --rm -p 7600:7600/udp -v dlc-config:/config dlc-server
FROM debian:12-slim AS build
WORKDIR /src
COPY scripts/install_deps.sh scripts/install_deps.sh
RUN ./scripts/install_deps.sh && rm -rf /var/lib/apt/lists/*
COPY . .
RUN cmake -S . -B build -DCMAKE_BUILD_TYPE=Release -DBUILD_TESTING=OFF -DDLC_CLIENT_SIM=OFF \
 && cmake --build build -j "$(nproc)" --target dlc_server dlc_client

FROM debian:12-slim
RUN apt-get update -qq \
 && apt-get install -y -qq --no-install-recommends libstdc++6 libsodium23 libprotobuf32 \
      libyaml-cpp0.7 \
 && rm -rf /var/lib/apt/lists/*
COPY --from=build /src/library_data /src/library_data
COPY --from=build /src/build/bin/dlc_server /src/build/bin/dlc_client /usr/local/bin/
ENV DLC_DATA_DIR=/src/library_data XDG_CONFIG_HOME=/config
VOLUME /config
EXPOSE 7600/udp
CMD ["dlc_server", "--bind", "0.0.0.0", "--port", "7600"]
