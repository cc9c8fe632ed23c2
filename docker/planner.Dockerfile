# Planner image: the planner tools and the MuJoCo simulator, built on Debian 12 with the same
# install script as ./dlc; the image that runs them holds the programs, the shipped data and the
# runtime libraries only (no compiler, no sources).
#   docker build -f docker/planner.Dockerfile -t dlc-planner .
#   docker run --rm dlc-planner dlc_plan --motion front_jump --x 0.6
FROM debian:12-slim AS build
WORKDIR /src
COPY scripts/install_deps.sh scripts/install_deps.sh
RUN ./scripts/install_deps.sh && rm -rf /var/lib/apt/lists/*
COPY . .
RUN cmake -S . -B build -DCMAKE_BUILD_TYPE=Release -DBUILD_TESTING=OFF \
 && cmake --build build -j "$(nproc)" --target dlc_plan dlc_demo dlc_bench dlc_cspace \
      dlc_library dlc_model dlc_sim

FROM debian:12-slim
RUN apt-get update -qq \
 && apt-get install -y -qq --no-install-recommends libstdc++6 libsodium23 libprotobuf32 \
      libyaml-cpp0.7 libmujoco2.2.2 libpng16-16 libegl1 libegl-mesa0 libgl1-mesa-dri \
 && rm -rf /var/lib/apt/lists/*
# The programs look for their data where they were built (/src/library_data).
COPY --from=build /src/library_data /src/library_data
COPY --from=build /src/build/bin/dlc_plan /src/build/bin/dlc_demo /src/build/bin/dlc_bench \
     /src/build/bin/dlc_cspace /src/build/bin/dlc_library /src/build/bin/dlc_model \
     /src/build/bin/dlc_sim /usr/local/bin/
ENV DLC_DATA_DIR=/src/library_data
WORKDIR /work
# Plans and simulates the demo set.
CMD ["dlc_demo", "--out", "/tmp/out"]
