// STAND-IN for the ESP8266 core's BearSSL::WiFiClientSecure, X509List and
// PrivateKey on the host, on OpenSSL and libmosquitto -- not BearSSL.
//
// It exists because no ESP toolchain is packaged here (see Arduino.h). It keeps
// the API a sketch uses (the names and signatures of
// libraries/ESP8266WiFi/src/WiFiClientSecureBearSSL.h and BearSSLHelpers.h) and
// what the sketch can see of it:
// - X509List and PrivateKey take PEM text, as the real ones do; PrivateKey tells
//   RSA from EC.
// - connect(name, port) makes the TCP connection and the TLS handshake, checking
//   the chain against the trust anchors and the name against the certificate;
//   connect(IPAddress, port) checks no name, as BearSSL, which matches DNS names
//   only, is given none then. setInsecure() checks nothing.
// - getLastSSLError() gives BearSSL's code for what failed, mapped from
//   OpenSSL's verdict: an untrusted chain BR_ERR_X509_NOT_TRUSTED, another host
//   name BR_ERR_X509_BAD_SERVER_NAME, dates BR_ERR_X509_EXPIRED, a peer that
//   closes during the handshake BR_ERR_OK (as the core's _run_until reports a
//   closed socket: no engine error), one that answers something other than TLS
//   BR_ERR_UNSUPPORTED_VERSION, a fatal alert from the peer its number with the
//   text "SSL received fatal alert - ...". The texts are BearSSL's.
// Differences: the handshake is OpenSSL's (TLS 1.3 where the broker offers it;
// BearSSL stops at 1.2), and once it succeeded the stand-in closes it and
// PubSubClient's libmosquitto connection makes its own with the same settings
// (mosquitto_tls_set and friends), so a broker sees two TLS connections per
// attempt where the board makes one. Time comes from the host's clock;
// setX509Time() is kept but OpenSSL checks dates against the host's clock.
#ifndef COLC_HOST_ESP_BEARSSL_STAND_IN_H
#define COLC_HOST_ESP_BEARSSL_STAND_IN_H

#include <string>

// BearSSL's codes, with the values of bearssl_ssl.h and bearssl_x509.h
#define BR_ERR_OK 0
#define BR_ERR_UNSUPPORTED_VERSION 3
#define BR_ERR_BAD_VERSION 4
#define BR_ERR_BAD_LENGTH 5
#define BR_ERR_UNKNOWN_TYPE 9
#define BR_ERR_BAD_HANDSHAKE 14
#define BR_ERR_IO 31
#define BR_ERR_X509_OK 32
#define BR_ERR_X509_EXPIRED 54
#define BR_ERR_X509_BAD_SERVER_NAME 56
#define BR_ERR_X509_NOT_TRUSTED 62
#define BR_KEYTYPE_RSA 1
#define BR_KEYTYPE_EC 2
#define BR_KEYTYPE_KEYX 0x10
#define BR_KEYTYPE_SIGN 0x20

// What the stand-in PubSubClient hands libmosquitto (PEM texts; "" for none).
struct HostTls {
    std::string anchors, chain, key;
    bool insecure = false;
    bool check_name = true;        // false after connect(IPAddress): BearSSL gets no name
};

namespace BearSSL {

class X509List {
public:
    X509List() {}
    explicit X509List(const char *pemCert) { append(pemCert); }
    bool append(const char *pemCert);
    size_t getCount() const { return count_; }
    const std::string &pem() const { return pem_; }      // stand-in only

private:
    X509List(const X509List &) = delete;
    std::string pem_;
    size_t count_ = 0;
};

class PrivateKey {
public:
    PrivateKey() {}
    explicit PrivateKey(const char *pemKey) { parse(pemKey); }
    bool parse(const char *pemKey);
    bool isRSA() const { return type_ == BR_KEYTYPE_RSA; }
    bool isEC() const { return type_ == BR_KEYTYPE_EC; }
    const std::string &pem() const { return pem_; }      // stand-in only

private:
    PrivateKey(const PrivateKey &) = delete;
    std::string pem_;
    int type_ = 0;
};

class WiFiClientSecure : public WiFiClient {
public:
    void setInsecure() { tls_.insecure = true; tls_.anchors.clear(); }
    void setTrustAnchors(const X509List *ta) { tls_.insecure = false; tls_.anchors = ta->pem(); }
    void setX509Time(time_t now) { x509_time_ = now; }
    void setClientRSACert(const X509List *cert, const PrivateKey *sk) { client(cert, sk); }
    void setClientECCert(const X509List *cert, const PrivateKey *sk, unsigned, unsigned) {
        client(cert, sk);
    }
    int connect(const char *name, uint16_t port) override { return handshake(name, port, true); }
    int connect(IPAddress ip, uint16_t port) override { return handshake(ip.text(), port, false); }
    void stop() override;
    int getLastSSLError(char *dest = NULL, size_t len = 0);
    const HostTls *host_tls() const override { return &tls_; }

private:
    void client(const X509List *cert, const PrivateKey *sk) {
        tls_.chain = cert->pem();
        tls_.key = sk->pem();
    }
    int handshake(const char *host, uint16_t port, bool check_name);

    HostTls tls_;
    time_t x509_time_ = 0;
    int error_ = BR_ERR_OK;
    bool alert_ = false;           // error_ is the number of an alert the peer sent
};

}  // namespace BearSSL

#endif
