"""What the host stand-in for the ESP8266 (tests/mqtt/host_esp/) is built from:
its sources, and the libraries a sketch linked with it needs (libmosquitto for
PubSubClient, OpenSSL for BearSSL::WiFiClientSecure)."""

SOURCES = ("main.cpp", "PubSubClient.cpp", "WiFiClient.cpp", "WiFiClientSecureBearSSL.cpp")
LIBRARIES = ("-lmosquitto", "-lssl", "-lcrypto")
