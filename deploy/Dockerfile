# CPU image of the sparkd daemon (control plane + reasoner + planner). No weights are downloaded:
# the shipped checkpoints in sparkd/assets are part of the image.
FROM python:3.11-slim
ENV PYTHONDONTWRITEBYTECODE=1 PIP_NO_CACHE_DIR=1
RUN useradd --create-home --uid 10001 sparkd
WORKDIR /opt/sparkd
COPY clients/python clients/python
COPY pyproject.toml README.md ./
COPY sparkd sparkd
COPY configs configs
RUN pip install --index-url https://download.pytorch.org/whl/cpu "torch==2.13.0" \
 && pip install ./clients/python . \
 && rm -rf /root/.cache
USER sparkd
EXPOSE 8600 7447
# Binding 0.0.0.0 requires SPARKD_TOKEN (the daemon refuses to start without it).
ENTRYPOINT ["sparkd", "serve"]
CMD ["--host", "0.0.0.0", "--zenoh-listen", "tcp/0.0.0.0:7447"]
HEALTHCHECK --interval=10s --timeout=3s CMD python -c "import urllib.request,sys; sys.exit(urllib.request.urlopen('http://127.0.0.1:8600/healthz').status != 200)"
