#!/bin/bash
# The image's HEALTHCHECK: healthy while 127.0.0.1:$GS_HEALTH_PORT accepts a TCP connection (the
# sim's monitor port, which logs the visit at info, or the master's or a swap's listener, which log
# nothing for a peer that never says hello). Without GS_HEALTH_PORT (a client, which listens on
# nothing) the process running is enough.
[[ -z ${GS_HEALTH_PORT:-} ]] && exit 0
exec 3<>"/dev/tcp/127.0.0.1/$GS_HEALTH_PORT" || { echo "nothing accepts on port $GS_HEALTH_PORT"; exit 1; }
exec 3>&-
exit 0
