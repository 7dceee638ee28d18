// STAND-IN for the ESP8266 core's WiFi library on the host -- not the real one.
//
// It exists because no ESP toolchain is packaged here (see Arduino.h). There is
// no radio: WiFi.begin(ssid, password) joins the network when the ssid and
// password match COLC_HOST_WIFI_SSID and COLC_HOST_WIFI_PASSWORD (each checked
// only when set), COLC_HOST_WIFI_JOIN_MS milliseconds later on the sketch's
// clock (default 0; status() is WL_DISCONNECTED until then, as on the board);
// otherwise status() stays WL_NO_SSID_AVAIL or WL_WRONG_PASSWORD, as the real
// library reports. Every begin() is noted on stderr. WiFiClient carries no
// traffic (see below); BearSSL::WiFiClientSecure is in WiFiClientSecureBearSSL.h.
#ifndef COLC_HOST_ESP_WIFI_STAND_IN_H
#define COLC_HOST_ESP_WIFI_STAND_IN_H

#include <arpa/inet.h>

#include "Arduino.h"

typedef enum {
    WL_IDLE_STATUS = 0,
    WL_NO_SSID_AVAIL = 1,
    WL_SCAN_COMPLETED = 2,
    WL_CONNECTED = 3,
    WL_CONNECT_FAILED = 4,
    WL_CONNECTION_LOST = 5,
    WL_WRONG_PASSWORD = 6,
    WL_DISCONNECTED = 7,
} wl_status_t;

typedef enum { WIFI_OFF = 0, WIFI_STA = 1, WIFI_AP = 2, WIFI_AP_STA = 3 } WiFiMode_t;

class ESP8266WiFiClass {
public:
    wl_status_t begin(const char *ssid, const char *password = NULL) {
        const char *want_ssid = getenv("COLC_HOST_WIFI_SSID");
        const char *want_password = getenv("COLC_HOST_WIFI_PASSWORD");
        const char *given = password ? password : "";
        if (want_ssid && strcmp(want_ssid, ssid) != 0) {
            status_ = WL_NO_SSID_AVAIL;
        } else if (want_password && strcmp(want_password, given) != 0) {
            status_ = WL_WRONG_PASSWORD;
        } else {
            status_ = WL_CONNECTED;
        }
        const char *join = getenv("COLC_HOST_WIFI_JOIN_MS");
        joined_at_ = millis() + (join ? strtoul(join, NULL, 10) : 0);
        fprintf(stderr, "stand-in: WiFi.begin(\"%s\") -> status %d at t=%lu ms\n", ssid,
                (int)status_, (unsigned long)joined_at_);
        return status();
    }
    wl_status_t status() {
        if (status_ == WL_CONNECTED && (int32_t)(millis() - joined_at_) < 0) {
            return WL_DISCONNECTED;
        }
        return status_;
    }
    bool mode(WiFiMode_t mode) { mode_ = mode; return true; }
    void persistent(bool persistent) { persistent_ = persistent; }
    bool setAutoReconnect(bool) { return true; }

private:
    wl_status_t status_ = WL_IDLE_STATUS;
    uint32_t joined_at_ = 0;
    WiFiMode_t mode_ = WIFI_OFF;
    bool persistent_ = true;
};

extern ESP8266WiFiClass WiFi;

// An address in text form, as the core's IPAddress::fromString takes it (IPv4 only).
class IPAddress {
public:
    bool fromString(const char *address) {
        struct in_addr parsed;
        if (inet_pton(AF_INET, address, &parsed) != 1) {
            return false;
        }
        inet_ntop(AF_INET, &parsed, text_, sizeof text_);
        return true;
    }
    const char *text() const { return text_; }

private:
    char text_[INET_ADDRSTRLEN] = "0.0.0.0";
};

struct HostTls;     // WiFiClientSecureBearSSL.h: what a secure client asks of the broker

class Client {
public:
    virtual ~Client() {}
    virtual int connect(IPAddress address, uint16_t port) = 0;
    virtual int connect(const char *host, uint16_t port) = 0;
    virtual int available() = 0;
    virtual uint8_t connected() = 0;
    virtual void stop() = 0;
    // stand-in only: the TLS settings (nullptr: plain), and the connection's
    // state as the stand-in PubSubClient's libmosquitto connection has it
    virtual const HostTls *host_tls() const { return nullptr; }
    virtual void host_open(bool) {}
};

// Carries no traffic: the stand-in PubSubClient's libmosquitto connection does.
// What a sketch can ask of it follows that connection: PubSubClient marks it open
// when the TCP connection is up and closed when the broker closes it, and
// available() is 0 (libmosquitto reads what arrives), so a sketch that watches
// available() and connected() while PubSubClient waits for the CONNACK sees a
// connection that the broker closed without a word, as on the board.
class WiFiClient : public Client {
public:
    void setTimeout(unsigned long ms) { timeout_ms_ = ms; }
    unsigned long getTimeout() const { return timeout_ms_; }
    int available() override { return 0; }
    uint8_t connected() override { return open_; }
    // a plain client connects for real only to tell whether the port is open
    int connect(const char *host, uint16_t port) override;
    int connect(IPAddress address, uint16_t port) override { return connect(address.text(), port); }
    void stop() override;
    void host_open(bool open) override { open_ = open; }

protected:
    bool open_ = false;
    int fd_ = -1;                  // a connection of connect() (not PubSubClient's)
    unsigned long timeout_ms_ = 1000;
};

// stand-in only: a TCP connection to host:port within timeout_ms (every address
// of the name in turn), or -1
int host_tcp_connect(const char *host, uint16_t port, unsigned long timeout_ms);

#include "WiFiClientSecureBearSSL.h"

#endif
