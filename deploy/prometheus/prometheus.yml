global: {scrape_interval: 5s}
scrape_configs:
  - job_name: sparkd
    metrics_path: /metrics
    authorization: {type: Bearer, credentials_file: /etc/prometheus/sparkd_token}
    static_configs: [{targets: ["sparkd:8600"], labels: {robot: robot0}}]
