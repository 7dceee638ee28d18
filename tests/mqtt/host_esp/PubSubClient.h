// STAND-IN for Nick O'Leary's PubSubClient (2.8 API) on the host, backed by
// libmosquitto -- not the real library.
//
// It exists because no ESP toolchain is packaged here (see Arduino.h): the
// sketch colc generates for ESP8266ShieldBot runs on the PC and talks to a real
// broker. It keeps the behaviour of the real library that a sketch can see:
// QoS 0 publishing, clean sessions (after a reconnect nothing is subscribed),
// the callback gets a NUL-terminated topic and a payload that is not
// terminated, an incoming packet larger than the buffer (setBufferSize, 256
// bytes by default) is dropped, publish() refuses a packet that does not fit,
// connect() blocks until the broker's CONNACK or the socket timeout, and
// state() uses the library's codes. Differences: a lost connection is noticed
// when loop() next reads the socket, and one loop() may deliver several
// messages (the real one reads at most one packet per call). A SUBSCRIBE or
// PUBLISH with a topic MQTT forbids is "sent" and the next loop() finds the
// connection closed, as the broker closes it (libmosquitto itself would refuse
// to send it). Every connect()
// is noted on stderr with the sketch's clock, so a test can check the
// sketch's retry timing.
#ifndef COLC_HOST_ESP_PUBSUBCLIENT_STAND_IN_H
#define COLC_HOST_ESP_PUBSUBCLIENT_STAND_IN_H

#include <functional>

#include "Arduino.h"
#include "ESP8266WiFi.h"

#define MQTT_MAX_PACKET_SIZE 256
#define MQTT_KEEPALIVE 15
#define MQTT_SOCKET_TIMEOUT 15
#define MQTT_MAX_HEADER_SIZE 5

#define MQTT_CONNECTION_TIMEOUT -4
#define MQTT_CONNECTION_LOST -3
#define MQTT_CONNECT_FAILED -2
#define MQTT_DISCONNECTED -1
#define MQTT_CONNECTED 0
#define MQTT_CONNECT_BAD_PROTOCOL 1
#define MQTT_CONNECT_BAD_CLIENT_ID 2
#define MQTT_CONNECT_UNAVAILABLE 3
#define MQTT_CONNECT_BAD_CREDENTIALS 4
#define MQTT_CONNECT_UNAUTHORIZED 5

// as the real library declares it for ESP8266 and ESP32
#define MQTT_CALLBACK_SIGNATURE std::function<void(char *, uint8_t *, unsigned int)> callback

struct mosquitto;
struct mosquitto_message;

class PubSubClient {
public:
    PubSubClient();
    explicit PubSubClient(Client &client);
    ~PubSubClient();

    PubSubClient &setServer(const char *domain, uint16_t port);
    PubSubClient &setCallback(MQTT_CALLBACK_SIGNATURE);
    PubSubClient &setClient(Client &client);
    PubSubClient &setKeepAlive(uint16_t keepAlive);
    PubSubClient &setSocketTimeout(uint16_t timeout);
    boolean setBufferSize(uint16_t size);
    uint16_t getBufferSize();

    boolean connect(const char *id);
    boolean connect(const char *id, const char *user, const char *pass);
    void disconnect();
    boolean publish(const char *topic, const char *payload);
    boolean publish(const char *topic, const char *payload, boolean retained);
    boolean publish(const char *topic, const uint8_t *payload, unsigned int plength);
    boolean publish(const char *topic, const uint8_t *payload, unsigned int plength,
                    boolean retained);
    boolean subscribe(const char *topic);
    boolean subscribe(const char *topic, uint8_t qos);
    boolean unsubscribe(const char *topic);
    boolean loop();
    boolean connected();
    int state();

private:
    static void on_connect(struct mosquitto *, void *self, int rc);
    static void on_disconnect(struct mosquitto *, void *self, int rc);
    static void on_message(struct mosquitto *, void *self, const struct mosquitto_message *m);
    void drop();
    boolean refused_by_broker(const char *packet, const char *topic);

    struct mosquitto *mosq_ = nullptr;
    Client *client_ = nullptr;
    std::function<void(char *, uint8_t *, unsigned int)> callback_;
    const char *domain_ = nullptr;
    uint16_t port_ = 1883;
    uint16_t keep_alive_ = MQTT_KEEPALIVE;
    uint16_t socket_timeout_ = MQTT_SOCKET_TIMEOUT;
    uint16_t buffer_size_ = MQTT_MAX_PACKET_SIZE;
    int state_ = MQTT_DISCONNECTED;
    bool connack_ = false;
    bool broker_closing_ = false;     // sent a topic the broker drops a client for
    int connack_code_ = 0;
};

#endif
