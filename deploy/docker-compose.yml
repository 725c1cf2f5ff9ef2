# zenohd router + sparkd daemon (robot side); `--profile gpu` adds a reasoner on a GPU host.
# SPARKD_TOKEN must be set in the environment (or an .env file) before `docker compose up`.
services:
  zenohd:
    image: eclipse/zenoh:1.0.0
    command: ["-c", "/etc/zenoh/router.json5"]
    volumes: ["./zenoh/router.json5:/etc/zenoh/router.json5:ro", "./zenoh/certs:/etc/zenoh/certs:ro"]
    ports: ["7447:7447", "7443:7443"]
    restart: unless-stopped

  sparkd:
    build: {context: .., dockerfile: deploy/Dockerfile}
    environment:
      SPARKD_TOKEN: ${SPARKD_TOKEN:?set SPARKD_TOKEN}
      SPARKD_ROBOT__ID: robot0
    command: ["--host", "0.0.0.0", "--zenoh-listen", "tcp/0.0.0.0:7448",
              "--set", "zenoh.connect=[\"tcp/zenohd:7447\"]"]
    ports: ["8600:8600"]
    depends_on: [zenohd]
    stop_grace_period: 10s
    restart: unless-stopped

  reasoner-gpu:
    profiles: ["gpu"]
    build: {context: .., dockerfile: deploy/Dockerfile}
    entrypoint: ["python", "-m", "sparkd.runtime.reasoner"]
    environment:
      SPARKD_CONFIG_JSON: '{"robot": {"id": "robot0", "key_prefix": "sparkd"}, "zenoh": {"connect": ["tcp/zenohd:7447"]}}'
    deploy:
      resources:
        reservations:
          devices: [{driver: nvidia, count: 1, capabilities: [gpu]}]
    depends_on: [zenohd]
    restart: unless-stopped

  prometheus:
    profiles: ["monitoring"]
    image: prom/prometheus:v2.53.0
    volumes: ["./prometheus/prometheus.yml:/etc/prometheus/prometheus.yml:ro"]
    ports: ["9090:9090"]
