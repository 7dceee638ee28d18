// STAND-IN for BearSSL::WiFiClientSecure on the host, on OpenSSL -- see
// WiFiClientSecureBearSSL.h for what it keeps of the real client and where it
// differs. It exists because no ESP toolchain is packaged here.
#include "ESP8266WiFi.h"

#include <openssl/err.h>
#include <openssl/pem.h>
#include <openssl/ssl.h>
#include <openssl/x509v3.h>
#include <unistd.h>

namespace BearSSL {

static size_t count_blocks(const char *pem, const char *begin) {
    size_t n = 0;
    for (const char *at = strstr(pem, begin); at != nullptr; at = strstr(at + 1, begin)) {
        n++;
    }
    return n;
}

bool X509List::append(const char *pemCert) {
    size_t found = count_blocks(pemCert, "-----BEGIN CERTIFICATE-----");
    if (found == 0) {
        return false;
    }
    pem_ += pemCert;
    count_ += found;
    return true;
}

bool PrivateKey::parse(const char *pemKey) {
    BIO *bio = BIO_new_mem_buf(pemKey, -1);
    EVP_PKEY *key = PEM_read_bio_PrivateKey(bio, nullptr, nullptr, nullptr);
    BIO_free(bio);
    type_ = 0;
    if (key == nullptr) {
        return false;
    }
    int id = EVP_PKEY_get_base_id(key);
    type_ = id == EVP_PKEY_RSA ? BR_KEYTYPE_RSA : id == EVP_PKEY_EC ? BR_KEYTYPE_EC : 0;
    EVP_PKEY_free(key);
    pem_ = pemKey;
    return type_ != 0;
}

// Every certificate of a PEM text, in order.
template <typename Each>
static void each_certificate(const std::string &pem, Each each) {
    BIO *bio = BIO_new_mem_buf(pem.data(), (int)pem.size());
    X509 *certificate;
    while ((certificate = PEM_read_bio_X509(bio, nullptr, nullptr, nullptr)) != nullptr) {
        each(certificate);
    }
    ERR_clear_error();      // the end of the text reads as an error
    BIO_free(bio);
}

static SSL_CTX *context_for(const HostTls &tls) {
    SSL_CTX *ctx = SSL_CTX_new(TLS_client_method());
    SSL_CTX_set_max_proto_version(ctx, TLS1_2_VERSION);     // as far as BearSSL goes
    if (tls.insecure) {
        SSL_CTX_set_verify(ctx, SSL_VERIFY_NONE, nullptr);
    } else {
        SSL_CTX_set_verify(ctx, SSL_VERIFY_PEER, nullptr);
        X509_STORE *store = SSL_CTX_get_cert_store(ctx);
        each_certificate(tls.anchors, [store](X509 *c) {
            X509_STORE_add_cert(store, c);
            X509_free(c);
        });
    }
    if (!tls.chain.empty() && !tls.key.empty()) {
        bool first = true;
        each_certificate(tls.chain, [ctx, &first](X509 *c) {
            if (first) {
                SSL_CTX_use_certificate(ctx, c);
                X509_free(c);
                first = false;
            } else {
                SSL_CTX_add_extra_chain_cert(ctx, c);     // takes it
            }
        });
        BIO *bio = BIO_new_mem_buf(tls.key.data(), (int)tls.key.size());
        EVP_PKEY *key = PEM_read_bio_PrivateKey(bio, nullptr, nullptr, nullptr);
        BIO_free(bio);
        if (key != nullptr) {
            SSL_CTX_use_PrivateKey(ctx, key);
            EVP_PKEY_free(key);
        }
    }
    return ctx;
}

// BearSSL's code for what OpenSSL found wrong (see the header); *alert is set
// when the code is the number of an alert the peer sent.
static int bearssl_code(SSL *ssl, int result, bool *alert) {
    long verdict = SSL_get_verify_result(ssl);
    if (verdict == X509_V_ERR_HOSTNAME_MISMATCH) {
        return BR_ERR_X509_BAD_SERVER_NAME;
    }
    if (verdict == X509_V_ERR_CERT_HAS_EXPIRED || verdict == X509_V_ERR_CERT_NOT_YET_VALID) {
        return BR_ERR_X509_EXPIRED;
    }
    if (verdict != X509_V_OK) {
        return BR_ERR_X509_NOT_TRUSTED;
    }
    int kind = SSL_get_error(ssl, result);
    int reason = ERR_GET_REASON(ERR_peek_last_error());
    if (reason >= SSL_AD_REASON_OFFSET && reason < SSL_AD_REASON_OFFSET + 256) {
        *alert = true;
        return reason - SSL_AD_REASON_OFFSET;
    }
    if (reason == SSL_R_WRONG_VERSION_NUMBER || reason == SSL_R_UNKNOWN_PROTOCOL ||
        reason == SSL_R_PACKET_LENGTH_TOO_LONG || reason == SSL_R_RECORD_LENGTH_MISMATCH) {
        return BR_ERR_UNSUPPORTED_VERSION;      // an answer, but not TLS
    }
    if (kind == SSL_ERROR_SYSCALL || kind == SSL_ERROR_ZERO_RETURN ||
        reason == SSL_R_UNEXPECTED_EOF_WHILE_READING) {
        return BR_ERR_OK;       // the peer closed: the core's _run_until sets no error
    }
    return BR_ERR_BAD_HANDSHAKE;
}

int WiFiClientSecure::handshake(const char *host, uint16_t port, bool check_name) {
    stop();
    error_ = BR_ERR_OK;
    alert_ = false;
    tls_.check_name = check_name;
    int fd = host_tcp_connect(host, port, timeout_ms_);
    if (fd < 0) {
        fprintf(stderr, "stand-in: t=%lu ms WiFiClientSecure.connect(\"%s\", %u) -> no TCP "
                "connection\n", (unsigned long)millis(), host, (unsigned)port);
        return 0;
    }
    SSL_CTX *ctx = context_for(tls_);
    SSL *ssl = SSL_new(ctx);
    SSL_set_fd(ssl, fd);
    if (check_name) {
        SSL_set_tlsext_host_name(ssl, host);
        if (!tls_.insecure) {
            SSL_set1_host(ssl, host);
        }
    }
    ERR_clear_error();
    int result = SSL_connect(ssl);
    if (result == 1) {
        open_ = true;
    } else {
        error_ = bearssl_code(ssl, result, &alert_);
    }
    fprintf(stderr, "stand-in: t=%lu ms WiFiClientSecure.connect(\"%s\", %u) -> %d (BearSSL "
            "error %d%s)\n", (unsigned long)millis(), host, (unsigned)port, result == 1,
            error_, alert_ ? ", an alert" : "");
    // PubSubClient's libmosquitto connection makes its own TLS connection
    SSL_free(ssl);
    SSL_CTX_free(ctx);
    close(fd);
    ERR_clear_error();
    return result == 1 ? 1 : 0;
}

void WiFiClientSecure::stop() {
    WiFiClient::stop();
    error_ = BR_ERR_OK;
    alert_ = false;
}

// BearSSL's own words for the codes the stand-in gives
static const char *bearssl_text(int code) {
    switch (code) {
    case BR_ERR_OK: return "OK";
    case BR_ERR_UNSUPPORTED_VERSION: return "Incoming protocol or record version is unsupported.";
    case BR_ERR_BAD_HANDSHAKE: return "Incoming handshake message decoding failed.";
    case BR_ERR_X509_EXPIRED: return "Certificate is expired or not yet valid.";
    case BR_ERR_X509_BAD_SERVER_NAME: return "Expected server name was not found in the chain.";
    case BR_ERR_X509_NOT_TRUSTED: return "Chain could not be linked to a trust anchor.";
    default: return "Unknown error code.";
    }
}

int WiFiClientSecure::getLastSSLError(char *dest, size_t len) {
    if (dest != nullptr && len > 0) {
        snprintf(dest, len, "%s%s", alert_ ? "SSL received fatal alert - " : "",
                 bearssl_text(error_));
    }
    return error_;
}

}  // namespace BearSSL
