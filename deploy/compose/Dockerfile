# One image with every DSAA binary; each compose service runs one of them.
FROM debian:12
WORKDIR /dsaa
COPY . /dsaa
RUN scripts/setup.sh && scripts/build.sh && rm -rf /var/lib/apt/lists/*
ENV DSAA_QOS_FILE=/dsaa/deploy/qos/dsaa_qos.xml
