// STAND-IN for the ESP8266 core's WiFiClient on the host -- see ESP8266WiFi.h. A
// plain client connects for real (a sketch may open one to see whether a port
// is open); PubSubClient's traffic goes through libmosquitto instead.
#include "ESP8266WiFi.h"

#include <fcntl.h>
#include <netdb.h>
#include <poll.h>
#include <sys/socket.h>
#include <unistd.h>

int host_tcp_connect(const char *host, uint16_t port, unsigned long timeout_ms) {
    struct addrinfo hints = {}, *found = nullptr;
    hints.ai_family = AF_UNSPEC;
    hints.ai_socktype = SOCK_STREAM;
    char service[8];
    snprintf(service, sizeof service, "%u", (unsigned)port);
    if (getaddrinfo(host, service, &hints, &found) != 0) {
        return -1;
    }
    int fd = -1;
    for (struct addrinfo *a = found; a != nullptr && fd < 0; a = a->ai_next) {
        fd = socket(a->ai_family, a->ai_socktype, a->ai_protocol);
        if (fd < 0) {
            continue;
        }
        // the timeout of the board's connect: non-blocking, then wait for it
        int flags = fcntl(fd, F_GETFL);
        fcntl(fd, F_SETFL, flags | O_NONBLOCK);
        int error = 0;
        if (::connect(fd, a->ai_addr, a->ai_addrlen) != 0) {
            struct pollfd wait = {fd, POLLOUT, 0};
            socklen_t length = sizeof error;
            if (errno != EINPROGRESS || poll(&wait, 1, (int)timeout_ms) != 1 ||
                getsockopt(fd, SOL_SOCKET, SO_ERROR, &error, &length) != 0) {
                error = -1;
            }
        }
        if (error != 0) {
            close(fd);
            fd = -1;
            continue;
        }
        fcntl(fd, F_SETFL, flags);
        struct timeval limit = {(time_t)(timeout_ms / 1000), (suseconds_t)(timeout_ms % 1000) * 1000};
        setsockopt(fd, SOL_SOCKET, SO_RCVTIMEO, &limit, sizeof limit);
        setsockopt(fd, SOL_SOCKET, SO_SNDTIMEO, &limit, sizeof limit);
    }
    freeaddrinfo(found);
    return fd;
}

int WiFiClient::connect(const char *host, uint16_t port) {
    stop();
    fd_ = host_tcp_connect(host, port, timeout_ms_);
    open_ = fd_ >= 0;
    fprintf(stderr, "stand-in: t=%lu ms WiFiClient.connect(\"%s\", %u) -> %d\n",
            (unsigned long)millis(), host, (unsigned)port, open_ ? 1 : 0);
    return open_ ? 1 : 0;
}

void WiFiClient::stop() {
    if (fd_ >= 0) {
        close(fd_);
        fd_ = -1;
    }
    open_ = false;
}
