// STAND-IN for PubSubClient on the host, on libmosquitto -- see PubSubClient.h
// for what it keeps of the real library and where it differs. It exists because
// no ESP toolchain is packaged here.
#include "PubSubClient.h"

#include <mosquitto.h>
#include <stdlib.h>
#include <string.h>
#include <errno.h>
#include <sys/socket.h>
#include <sys/stat.h>
#include <unistd.h>

#include <string>
#include <vector>

// libmosquitto takes certificates and keys as files: the PEM texts the sketch
// holds are written once to a private folder of the process, removed at exit.
static std::string tls_folder;

static void remove_tls_folder() {
    for (const char *name : {"ca.pem", "cert.pem", "key.pem"}) {
        unlink((tls_folder + "/" + name).c_str());
    }
    rmdir(tls_folder.c_str());
}

static const char *tls_file(const char *name, const std::string &pem) {
    if (pem.empty()) {
        return nullptr;
    }
    if (tls_folder.empty()) {
        const char *tmp = getenv("TMPDIR");
        std::string pattern = std::string(tmp && *tmp ? tmp : "/tmp") + "/colc-host-tls-XXXXXX";
        std::vector<char> buffer(pattern.begin(), pattern.end());
        buffer.push_back('\0');
        if (mkdtemp(buffer.data()) == nullptr) {
            return nullptr;
        }
        tls_folder = buffer.data();
        atexit(remove_tls_folder);
    }
    static std::string paths[3];
    std::string &path = paths[name[0] == 'c' ? (name[1] == 'a' ? 0 : 1) : 2];
    path = tls_folder + "/" + name;
    FILE *out = fopen(path.c_str(), "w");
    if (out == nullptr) {
        return nullptr;
    }
    fchmod(fileno(out), 0600);
    fwrite(pem.data(), 1, pem.size(), out);
    fclose(out);
    return path.c_str();
}

// The TLS settings of the sketch's WiFiClientSecure, as libmosquitto takes them:
// the authorities, the client certificate and key, and for setInsecure() no
// check of the chain (cert_reqs 0, SSL_VERIFY_NONE) nor of the name; a broker
// reached by its address has no name checked, as BearSSL is given none then.
static bool apply_tls(struct mosquitto *mosq, const HostTls &tls) {
    const char *ca = tls_file("ca.pem", tls.anchors);
    const char *cert = tls.key.empty() ? nullptr : tls_file("cert.pem", tls.chain);
    const char *key = cert == nullptr ? nullptr : tls_file("key.pem", tls.key);
    int rc = mosquitto_tls_set(mosq, ca, ca == nullptr ? "/etc/ssl/certs" : nullptr, cert, key,
                               nullptr);
    if (rc == MOSQ_ERR_SUCCESS) {
        rc = mosquitto_tls_opts_set(mosq, tls.insecure ? 0 : 1, "tlsv1.2", nullptr);
    }
    if (rc == MOSQ_ERR_SUCCESS) {
        rc = mosquitto_tls_insecure_set(mosq, tls.insecure || !tls.check_name);
    }
    if (rc != MOSQ_ERR_SUCCESS) {
        fprintf(stderr, "stand-in: libmosquitto refused the TLS settings: %s\n",
                mosquitto_strerror(rc));
    }
    return rc == MOSQ_ERR_SUCCESS;
}

// Whether libmosquitto's socket is connected (the TCP connection is up).
static bool tcp_up(struct mosquitto *mosq) {
    int fd = mosquitto_socket(mosq);
    struct sockaddr_storage peer;
    socklen_t length = sizeof peer;
    return fd >= 0 && getpeername(fd, (struct sockaddr *)&peer, &length) == 0;
}

static void note_connect(const char *id, const char *host, uint16_t port, const char *user,
                         int state) {
    // the sketch's own clock, so a test can check how often the sketch retries
    fprintf(stderr, "stand-in: t=%lu ms PubSubClient.connect(\"%s\"%s%s%s) to %s:%u -> state %d\n",
            (unsigned long)millis(), id, user ? ", \"" : "", user ? user : "", user ? "\"" : "",
            host ? host : "(no server)", (unsigned)port, state);
}

PubSubClient::PubSubClient() {}

PubSubClient::PubSubClient(Client &client) : client_(&client) {}

PubSubClient::~PubSubClient() { drop(); }

PubSubClient &PubSubClient::setServer(const char *domain, uint16_t port) {
    domain_ = domain;
    port_ = port;
    return *this;
}

PubSubClient &PubSubClient::setCallback(MQTT_CALLBACK_SIGNATURE) {
    callback_ = callback;
    return *this;
}

PubSubClient &PubSubClient::setClient(Client &client) {
    client_ = &client;
    return *this;
}

PubSubClient &PubSubClient::setKeepAlive(uint16_t keepAlive) {
    keep_alive_ = keepAlive;
    return *this;
}

PubSubClient &PubSubClient::setSocketTimeout(uint16_t timeout) {
    socket_timeout_ = timeout;
    return *this;
}

boolean PubSubClient::setBufferSize(uint16_t size) {
    if (size == 0) {
        return false;
    }
    buffer_size_ = size;
    return true;
}

uint16_t PubSubClient::getBufferSize() { return buffer_size_; }

void PubSubClient::drop() {
    if (mosq_ != nullptr) {
        mosquitto_destroy(mosq_);
        mosq_ = nullptr;
    }
}

boolean PubSubClient::connect(const char *id) { return connect(id, NULL, NULL); }

boolean PubSubClient::connect(const char *id, const char *user, const char *pass) {
    if (connected()) {
        return true;
    }
    static bool library_ready = false;
    if (!library_ready) {
        mosquitto_lib_init();
        library_ready = true;
    }
    drop();
    state_ = MQTT_CONNECT_FAILED;
    // the real library connects the client unless it is connected already (a
    // sketch may make the TLS handshake first); the stand-in's plain client only
    // follows libmosquitto's connection, a secure one makes the handshake
    const HostTls *tls = client_ != nullptr ? client_->host_tls() : nullptr;
    if (tls != nullptr && !client_->connected() && (domain_ == nullptr ||
                                                    !client_->connect(domain_, port_))) {
        note_connect(id, domain_, port_, user, state_);
        return false;
    }
    mosq_ = mosquitto_new(id, true, this);     // clean session, as the real library asks
    if (mosq_ == nullptr || domain_ == nullptr || (tls != nullptr && !apply_tls(mosq_, *tls))) {
        drop();
        note_connect(id, domain_, port_, user, state_);
        return false;
    }
    mosquitto_connect_callback_set(mosq_, on_connect);
    mosquitto_disconnect_callback_set(mosq_, on_disconnect);
    mosquitto_message_callback_set(mosq_, on_message);
    if (user != NULL) {
        mosquitto_username_pw_set(mosq_, user, pass);
    }
    connack_ = false;
    broker_closing_ = false;
    int rc = mosquitto_connect_async(mosq_, domain_, port_, keep_alive_);
    uint32_t start = millis();
    bool opened = false;        // the TCP connection came up (what the client sees)
    while (rc == MOSQ_ERR_SUCCESS && !connack_) {
        if (millis() - start >= socket_timeout_ * 1000UL) {
            state_ = MQTT_CONNECTION_TIMEOUT;
            break;
        }
        rc = mosquitto_loop(mosq_, 10, 1);
        // the connection was up if it is, or if it ended by the broker's close (an
        // end of file or a reset; a refused connect is an error of its own)
        if (!opened && (rc == MOSQ_ERR_SUCCESS ? tcp_up(mosq_) : rc == MOSQ_ERR_CONN_LOST ||
                                                   (rc == MOSQ_ERR_ERRNO && errno == ECONNRESET))) {
            opened = true;
            if (client_ != nullptr) {
                client_->host_open(true);
            }
        }
    }
    if (rc != MOSQ_ERR_SUCCESS && opened && !connack_ && client_ != nullptr) {
        // The broker closed the connection without a CONNACK. The real library does
        // not look: it waits for a byte until the socket timeout, asking available().
        client_->host_open(false);
        while (client_->available() == 0) {
            if (millis() - start >= socket_timeout_ * 1000UL) {
                state_ = MQTT_CONNECTION_TIMEOUT;
                break;
            }
            delay(1);
        }
    }
    if (connack_ && connack_code_ == 0) {
        state_ = MQTT_CONNECTED;
        if (client_ != nullptr) {
            client_->host_open(true);
        }
    } else {
        if (connack_) {
            state_ = connack_code_;        // the broker's CONNACK return code, 1..5
        }
        drop();
        if (client_ != nullptr) {
            client_->stop();               // as the real library does
        }
    }
    note_connect(id, domain_, port_, user, state_);
    return state_ == MQTT_CONNECTED;
}

void PubSubClient::disconnect() {
    if (mosq_ != nullptr) {
        mosquitto_disconnect(mosq_);
        mosquitto_loop(mosq_, 0, 1);
    }
    drop();
    if (client_ != nullptr) {
        client_->stop();
    }
    state_ = MQTT_DISCONNECTED;
}

boolean PubSubClient::publish(const char *topic, const char *payload) {
    return publish(topic, (const uint8_t *)payload, payload ? strlen(payload) : 0, false);
}

boolean PubSubClient::publish(const char *topic, const char *payload, boolean retained) {
    return publish(topic, (const uint8_t *)payload, payload ? strlen(payload) : 0, retained);
}

boolean PubSubClient::publish(const char *topic, const uint8_t *payload, unsigned int plength) {
    return publish(topic, payload, plength, false);
}

boolean PubSubClient::publish(const char *topic, const uint8_t *payload, unsigned int plength,
                              boolean retained) {
    if (!connected()) {
        return false;
    }
    // the real library builds the whole packet in its buffer
    if (buffer_size_ < MQTT_MAX_HEADER_SIZE + 2 + strnlen(topic, buffer_size_) + plength) {
        return false;
    }
    int rc = mosquitto_publish(mosq_, NULL, topic, (int)plength, payload, 0, retained);
    if (rc == MOSQ_ERR_INVAL || rc == MOSQ_ERR_MALFORMED_UTF8) {
        return refused_by_broker("PUBLISH", topic);
    }
    return rc == MOSQ_ERR_SUCCESS;
}

boolean PubSubClient::subscribe(const char *topic) { return subscribe(topic, 0); }

boolean PubSubClient::subscribe(const char *topic, uint8_t qos) {
    if (qos > 1 || buffer_size_ < 9 + strnlen(topic, buffer_size_) || !connected()) {
        return false;
    }
    int rc = mosquitto_subscribe(mosq_, NULL, topic, qos);
    if (rc == MOSQ_ERR_INVAL || rc == MOSQ_ERR_MALFORMED_UTF8) {
        return refused_by_broker("SUBSCRIBE", topic);
    }
    return rc == MOSQ_ERR_SUCCESS;
}

// libmosquitto will not send a topic that MQTT forbids (a misplaced wildcard, a
// wildcard in a publication, an empty topic, a control character); the real
// library sends it, and the broker closes the connection. So does the stand-in:
// the packet "is sent" (true), and the next loop() finds the connection lost.
boolean PubSubClient::refused_by_broker(const char *packet, const char *topic) {
    fprintf(stderr, "stand-in: t=%lu ms PubSubClient sent a %s for \"%s\": the broker closes "
            "the connection\n", (unsigned long)millis(), packet, topic);
    broker_closing_ = true;
    return true;
}

boolean PubSubClient::unsubscribe(const char *topic) {
    if (!connected()) {
        return false;
    }
    return mosquitto_unsubscribe(mosq_, NULL, topic) == MOSQ_ERR_SUCCESS;
}

boolean PubSubClient::loop() {
    if (!connected()) {
        return false;
    }
    if (broker_closing_ || mosquitto_loop(mosq_, 0, 1) != MOSQ_ERR_SUCCESS
        || state_ != MQTT_CONNECTED) {
        state_ = MQTT_CONNECTION_LOST;
        drop();
        if (client_ != nullptr) {
            client_->stop();               // as the real library's connected() does
        }
        fprintf(stderr, "stand-in: t=%lu ms PubSubClient lost the connection\n",
                (unsigned long)millis());
        return false;
    }
    return true;
}

boolean PubSubClient::connected() { return mosq_ != nullptr && state_ == MQTT_CONNECTED; }

int PubSubClient::state() { return state_; }

void PubSubClient::on_connect(struct mosquitto *, void *self, int rc) {
    PubSubClient *client = static_cast<PubSubClient *>(self);
    client->connack_ = true;
    client->connack_code_ = rc;
}

void PubSubClient::on_disconnect(struct mosquitto *, void *self, int) {
    PubSubClient *client = static_cast<PubSubClient *>(self);
    if (client->state_ == MQTT_CONNECTED) {
        client->state_ = MQTT_CONNECTION_LOST;
    }
}

void PubSubClient::on_message(struct mosquitto *, void *self, const struct mosquitto_message *m) {
    PubSubClient *client = static_cast<PubSubClient *>(self);
    if (!client->callback_) {
        return;
    }
    size_t topic_length = strlen(m->topic);
    size_t payload_length = m->payloadlen > 0 ? (size_t)m->payloadlen : 0;
    size_t remaining = 2 + topic_length + payload_length + (m->qos > 0 ? 2 : 0);
    size_t header = 1 + (remaining < 128 ? 1 : remaining < 16384 ? 2 : remaining < 2097152 ? 3 : 4);
    if (header + remaining > client->buffer_size_) {
        // the real library reads such a packet to its end and ignores it
        fprintf(stderr, "stand-in: PubSubClient dropped a %zu-byte packet on %s (buffer %u)\n",
                header + remaining, m->topic, (unsigned)client->buffer_size_);
        return;
    }
    // Exactly as large as the message, so that the sanitizers catch a sketch
    // that reads the (unterminated) payload past its length.
    uint8_t *packet = static_cast<uint8_t *>(malloc(topic_length + 1 + payload_length));
    memcpy(packet, m->topic, topic_length + 1);
    if (payload_length > 0) {
        memcpy(packet + topic_length + 1, m->payload, payload_length);
    }
    client->callback_(reinterpret_cast<char *>(packet), packet + topic_length + 1,
                      (unsigned int)payload_length);
    free(packet);
}
