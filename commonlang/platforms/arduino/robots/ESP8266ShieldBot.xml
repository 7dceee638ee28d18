<?xml version="1.0" encoding="UTF-8"?>
<!--
  A Shield-Bot whose brain is an ESP8266 WiFi board (e.g. a Wemos D1 mini),
  talking MQTT over WiFi with Nick O'Leary's PubSubClient (2.8 or later) and
  the ESP8266 Arduino core's ESP8266WiFi. docs/wifi-robots.md describes the kind.

  It moves and senses like ArduinoShieldBot, with the same pulse loop and the
  same pin and calibration constant names; it has no IR detectors (a script's
  Seeing*() calls get colc's warning and read false). The WiFi network and the
  broker come from the build (colc build -D WIFI_SSID=... -D MQTT_HOST=...),
  never from this file. Every configuration of this kind assigns the pins,
  the calibration and the MQTT limits named below (see ShieldBotWiFi1.xml).
-->
<robot-kind name="ESP8266ShieldBot" target="arduino" board="esp8266">
  <doc>Shield-Bot on an ESP8266 WiFi board: two continuous-rotation servos, two whiskers, an LED, MQTT over WiFi</doc>
  <!-- names: what the kind uses from each header; a sketch that uses none of them
       (a script without messaging) does not include it -->
  <import names="WiFi, WiFiClient, WL_CONNECTED, BearSSL, IPAddress">ESP8266WiFi.h</import>
  <import names="time_t">time.h</import>
  <import names="PubSubClient">PubSubClient.h</import>

  <parameter name="WIFI_SSID" required="true"><doc>name of the WiFi network to join</doc></parameter>
  <parameter name="WIFI_PASSWORD"><doc>WiFi passphrase (empty: an open network)</doc></parameter>
  <parameter name="MQTT_HOST" required="true"><doc>MQTT broker host name or address (an address saves a DNS lookup), or a URL mqtt://host[:port] or mqtts://host[:port] (TLS, port 8883 unless given)</doc></parameter>
  <parameter name="MQTT_PORT" type="int" default="1883"><doc>MQTT broker port</doc></parameter>
  <parameter name="MQTT_TLS" type="boolean" default="false"><doc>TLS to the broker (also: MQTT_HOST=mqtts://host)</doc></parameter>
  <!-- the board has no file system: colc reads these files when it builds and the
       sketch holds their PEM text (docs/wifi-robots.md, "A broker in the cloud") -->
  <parameter name="MQTT_CA_FILE" embed="certificates"><doc>the certificate authorities to trust, a PEM file read at build time (the board has none of its own)</doc></parameter>
  <parameter name="MQTT_CERT_FILE" embed="certificates"><doc>the robot's client certificate, a PEM file read at build time (empty: none)</doc></parameter>
  <parameter name="MQTT_KEY_FILE" embed="private-key"><doc>the client certificate's private key, an unencrypted PEM file read at build time</doc></parameter>
  <parameter name="MQTT_TLS_INSECURE" type="boolean" default="false"><doc>skip every check of the broker's certificate (self-signed test brokers only)</doc></parameter>
  <parameter name="NTP_SERVER" default="pool.ntp.org"><doc>where the robot sets its clock from, which it needs to check certificate dates (TLS only)</doc></parameter>
  <parameter name="MQTT_CLIENT_ID" default="colc-robot"><doc>MQTT client id; give every robot its own, the broker drops a client when another connects with its id</doc></parameter>
  <parameter name="MQTT_USERNAME"><doc>MQTT user name (empty: anonymous)</doc></parameter>
  <parameter name="MQTT_PASSWORD"><doc>MQTT password</doc></parameter>

  <!-- What a configuration assigns: GPIO numbers of the ESP8266, and MQTT limits whose
       buffers (queue, outbox and topics, about 20 KB at the most) fit its RAM. -->
  <setting name="LEFT_SERVO_PIN" min="0" max="16"><doc>a GPIO number (D5 is 14)</doc></setting>
  <setting name="RIGHT_SERVO_PIN" min="0" max="16"/>
  <setting name="LEFT_WHISKER_PIN" min="0" max="16"/>
  <setting name="RIGHT_WHISKER_PIN" min="0" max="16"/>
  <setting name="LED_PIN" min="0" max="16"/>
  <setting name="SERIAL_BAUD" min="300" max="2000000"/>
  <setting name="SERVO_STOP_US" min="1000" max="2000"><doc>the servo pulse that stops a wheel</doc></setting>
  <setting name="SERVO_SPEED_US" min="0" max="500"><doc>how far from the stop pulse full speed is</doc></setting>
  <setting name="TURN_MS_PER_DEGREE" min="1" max="100"/>
  <setting name="MQTT_TOPICS" min="1" max="32"><doc>topics subscribed at once</doc></setting>
  <setting name="MQTT_TOPIC_LIMIT" min="1" max="256"><doc>characters in a topic</doc></setting>
  <setting name="MQTT_QUEUE_LIMIT" min="1" max="16"><doc>messages held each way: received, and waiting for the connection</doc></setting>
  <setting name="MQTT_PAYLOAD_LIMIT" min="1" max="512"><doc>characters in a message</doc></setting>
  <setting name="MQTT_RETRY_MS" min="100" max="60000"><doc>the first wait before connecting again</doc></setting>
  <setting name="MQTT_MAX_RETRY_MS" min="100" max="600000"><doc>the longest wait before connecting again</doc></setting>
  <setting name="MQTT_CONNECT_TIMEOUT_MS" min="100" max="60000"/>
  <setting name="MQTT_SOCKET_TIMEOUT_S" min="1" max="255"/>
  <setting name="MQTT_KEEPALIVE_S" min="1" max="65535"><doc>MQTT's keep-alive interval; 65535 is the most MQTT allows</doc></setting>

  <setup><![CDATA[
    pinMode(LEFT_WHISKER_PIN, INPUT_PULLUP);
    pinMode(RIGHT_WHISKER_PIN, INPUT_PULLUP);
    pinMode(LEFT_SERVO_PIN, OUTPUT);
    pinMode(RIGHT_SERVO_PIN, OUTPUT);
  ]]></setup>

  <!-- a fault (docs/language.md#division-by-zero): stop the wheels and open the serial line, on which
       colc then reports it -->
  <fault><![CDATA[
    digitalWrite(LEFT_SERVO_PIN, LOW);    // no more pulses: the servos stop
    digitalWrite(RIGHT_SERVO_PIN, LOW);
    serialStart();
  ]]></fault>

  <helper name="driveFor"><![CDATA[
    // One pulse to each servo, both at once, so that the pair takes only as long as
    // its longer pulse; the shorter one ends first.
    void servoPulses(uint16_t leftUs, uint16_t rightUs) {
        bool leftShorter = leftUs <= rightUs;
        uint8_t shortPin = leftShorter ? LEFT_SERVO_PIN : RIGHT_SERVO_PIN;
        uint8_t longPin = leftShorter ? RIGHT_SERVO_PIN : LEFT_SERVO_PIN;
        uint16_t shortUs = leftShorter ? leftUs : rightUs;
        uint16_t longUs = leftShorter ? rightUs : leftUs;
        digitalWrite(shortPin, HIGH);
        digitalWrite(longPin, HIGH);
        delayMicroseconds(shortUs);
        digitalWrite(shortPin, LOW);
        delayMicroseconds(longUs - shortUs);
        digitalWrite(longPin, LOW);
    }

    // Hold both wheels at the given pulse widths (microseconds) for ms milliseconds,
    // counted from the call: it returns ms after it started, whatever servo frames
    // that spans (docs/language.md#time). A servo keeps the speed of its last pulse
    // until the next one, which it wants about every 20 ms: a pulse pair goes out at
    // once when the widths change and then every 20 ms, across calls too (a loop of
    // short drives keeps the servos' 20 ms frame), and a drive that ends between two
    // pulses just returns, its last frame cut short. A pair that would not end before
    // the deadline is not sent, so a drive shorter than its longer pulse (under 2 ms)
    // leaves the wheels as they were. Times are differences of micros(), right
    // across its wrap every 71 minutes (a longer drive is counted a minute at a
    // time, and millis() tells a last pulse that old from a recent one). While it
    // waits, the WiFi stack gets its turn (yield()): an ESP8266 that does not let it
    // run for about 3 s resets itself.
    void driveFor(uint16_t leftUs, uint16_t rightUs, int32_t ms) {
        static uint32_t pulsedUs, pulsedMs;           // when the last pair started
        static uint16_t pulsedLeft, pulsedRight;      // its widths (0: none yet)
        uint32_t start = micros();
        uint32_t pairUs = (leftUs > rightUs ? leftUs : rightUs) + 40;   // + the pin writes
        while (ms > 0) {
            int32_t part = ms < 60000 ? ms : 60000;
            ms -= part;
            uint32_t partUs = (uint32_t)part * 1000;
            for (;;) {
                uint32_t now = micros();
                uint32_t done = now - start;
                if (done >= partUs) {
                    break;
                }
                bool same = leftUs == pulsedLeft && rightUs == pulsedRight &&
                            millis() - pulsedMs < 1000;
                uint32_t since = now - pulsedUs;
                if ((!same || since >= 20000) && partUs - done >= pairUs) {
                    // on the 20 ms grid of the pulses before, unless a frame was missed
                    pulsedUs = same && since < 40000 ? pulsedUs + 20000 : now;
                    pulsedMs = millis();
                    pulsedLeft = leftUs;
                    pulsedRight = rightUs;
                    servoPulses(leftUs, rightUs);
                }
                yield();
            }
            start += partUs;
        }
    }
  ]]></helper>

  <helper name="serialStart"><![CDATA[
    // Serial starts on first use: by Log() or by the MQTT link's notes.
    void serialStart() {
        static bool started = false;
        if (!started) {
            Serial.begin(SERIAL_BAUD);
            started = true;
        }
    }
  ]]></helper>

  <helper name="pressed"><![CDATA[
    // A whisker closes its switch to ground when it touches something (the pin
    // is pulled up inside the ESP8266).
    bool pressed(uint8_t pin) {
        return digitalRead(pin) == LOW;
    }
  ]]></helper>

  <helper name="mqttLink"><![CDATA[
    // The robot's MQTT link over WiFi: one broker attempt at a time. service()
    // joins the WiFi network once (the WiFi stack keeps reconnecting by itself),
    // and while the link is down and the next attempt is due, makes one attempt:
    // PubSubClient's connect() opens the TCP connection (at most
    // MQTT_CONNECT_TIMEOUT_MS) and waits for the broker's CONNACK (at most
    // MQTT_SOCKET_TIMEOUT_S). Connected, it subscribes again to every topic (the
    // session is clean, the broker forgets them) and sends what was kept. After a
    // refusal, a timeout or a lost connection it waits MQTT_RETRY_MS, doubling
    // with each failure in a row up to MQTT_MAX_RETRY_MS, each wait up to 10 %
    // longer at random (robots that lost the same broker do not all come back at
    // once); the waits start again from MQTT_RETRY_MS once a connection has lasted
    // STEADY_MS, so a broker that drops the robot at once is not hammered. A robot
    // whose broker is away keeps driving. Every change of state is one line on
    // Serial. Messages on subscribed topics wait in a queue of MQTT_QUEUE_LIMIT;
    // when it is full the oldest is dropped. Payloads longer than
    // MQTT_PAYLOAD_LIMIT bytes and messages on topics not subscribed are ignored.
    // What the robot publishes while not connected waits too (up to
    // MQTT_QUEUE_LIMIT, the oldest dropped first) and is sent once the link is up,
    // as on the EV3. A topic the broker would refuse (and drop the robot for) is
    // ignored with one note: an invalid filter in Subscribe, a wildcard in
    // Publish, an empty or over-long topic, a control character, bytes that are
    // not UTF-8. Every buffer has a fixed size: nothing grows while the robot runs.
    //
    // TLS (MQTT_HOST=mqtts://..., or MQTT_TLS): BearSSL's WiFiClientSecure carries
    // the connection, trusting the authorities of MQTT_CA_FILE and showing the
    // client certificate of MQTT_CERT_FILE / MQTT_KEY_FILE, whose PEM text colc
    // put into the sketch (the board has no file system). Certificates have dates,
    // so the robot first sets its clock from NTP_SERVER; until it is set, attempts
    // wait (without blocking: configTime() only starts SNTP). The handshake is made
    // before PubSubClient's connect(), which then finds the connection open, so
    // that what went wrong is BearSSL's own error: not trusted, another host name,
    // expired, or no TLS answer at all. MQTT_TLS_INSECURE checks nothing.
    void mqttArrived(char *topic, uint8_t *payload, unsigned int length);

    // A WiFiClient that notices a broker closing the connection before it said a
    // word: PubSubClient's connect() asks available() while it waits for the
    // CONNACK, and a TLS port closes on a plain CONNECT without one, which the
    // library itself reports as a timeout.
    class WatchedClient : public WiFiClient {
    public:
        int available() override {
            int n = WiFiClient::available();
            if (n > 0) {
                answered = true;
            } else if (!answered && !WiFiClient::connected()) {
                closedUnanswered = true;
            }
            return n;
        }
        void watch() {
            answered = false;
            closedUnanswered = false;
        }
        bool closedUnanswered = false;

    private:
        bool answered = false;
    };

    class MqttLink {
    public:
        MqttLink() : client(net) {}

        void service() {
            if (!started) {
                start();
            }
            if (WiFi.status() != WL_CONNECTED) {
                if (!saidNoWifi) {
                    serialStart();
                    Serial.printf("colc: MQTT: waiting for the WiFi network %s (status %d)\r\n",
                                  WIFI_SSID, (int)WiFi.status());
                    saidNoWifi = true;
                }
                return;
            }
            saidNoWifi = false;
            if (up && !client.loop()) {     // false once the connection is gone
                up = false;
                int state = client.state();
                uint32_t wait = waitBeforeRetry();
                serialStart();
                Serial.printf("colc: MQTT: lost the broker %s:%u (state %d); retrying in %lu.%lu s\r\n",
                              host, (unsigned)port, state,
                              (unsigned long)(wait / 1000), (unsigned long)(wait % 1000 / 100));
            }
            if (up && (uint32_t)(millis() - connectedAt) >= STEADY_MS) {
                failures = 0;
            }
            if (!up && (int32_t)(millis() - retryAt) >= 0) {
                connect();
            }
        }

        void subscribe(const String &topic) {
            for (uint16_t i = 0; i < topicCount; i++) {
                if (strcmp(topics[i], topic.c_str()) == 0) {
                    return;   // subscribing twice is harmless
                }
            }
            const char *problem = topicProblem(topic, true);
            if (problem != NULL) {
                noteTopic("Subscribe", topic, problem);
                return;
            }
            if (topicCount == MQTT_TOPICS) {
                serialStart();
                Serial.printf("colc: MQTT: cannot subscribe to %s (at most %d topics)\r\n",
                              topic.c_str(), (int)MQTT_TOPICS);
                return;
            }
            memcpy(topics[topicCount], topic.c_str(), topic.length() + 1);
            topicCount++;
            if (up) {
                client.subscribe(topics[topicCount - 1]);
            }
        }

        void publish(const String &topic, const String &message) {
            const char *problem = topicProblem(topic, false);
            if (problem != NULL) {
                noteTopic("Publish", topic, problem);
                return;
            }
            if (up && client.connected()) {
                if (client.publish(topic.c_str(), message.c_str())) {
                    return;
                }
                if (client.connected()) {   // connected, so the packet was too large
                    serialStart();
                    Serial.printf("colc: MQTT: could not send %u bytes on %s (a packet holds %u bytes)\r\n",
                                  message.length(), topic.c_str(), (unsigned)client.getBufferSize());
                    return;
                }
            }
            keep(topic, message);
        }

        // Takes one queued message whose text is message, the oldest first.
        bool take(const String &message) {
            if (up) {
                client.loop();
            }
            for (uint16_t i = 0; i < queued; i++) {
                if (sameText(queue[i], message.c_str(), message.length())) {
                    memmove(&queue[i], &queue[i + 1], (queued - i - 1) * sizeof queue[0]);
                    queued--;
                    return true;
                }
            }
            return false;
        }

        void arrive(const char *topic, const uint8_t *payload, unsigned int length) {
            if (!wanted(topic)) {
                return;
            }
            if (length > (unsigned)MQTT_PAYLOAD_LIMIT) {
                if (!saidTooLong) {
                    serialStart();
                    Serial.printf("colc: MQTT: ignored a message of %u bytes on %s (limit %d), and will ignore such messages silently\r\n",
                                  length, topic, (int)MQTT_PAYLOAD_LIMIT);
                    saidTooLong = true;
                }
                return;
            }
            if (queued == MQTT_QUEUE_LIMIT) {   // full: the oldest message goes
                memmove(&queue[0], &queue[1], (queued - 1) * sizeof queue[0]);
                queued--;
            }
            queue[queued].length = length;
            memcpy(queue[queued].bytes, payload, length);
            queued++;
        }

    private:
        struct Message {
            uint16_t length;
            uint8_t bytes[MQTT_PAYLOAD_LIMIT];   // not terminated: a payload may hold a NUL
        };

        struct Outgoing {
            char topic[MQTT_TOPIC_LIMIT + 1];
            char message[MQTT_PAYLOAD_LIMIT + 1];
        };

        void keep(const String &topic, const String &message) {
            if (topic.length() > (unsigned)MQTT_TOPIC_LIMIT || message.length() > (unsigned)MQTT_PAYLOAD_LIMIT) {
                serialStart();
                Serial.printf("colc: MQTT: not connected, and %u bytes on %s are too many to keep (limits %d and %d)\r\n",
                              message.length(), topic.c_str(), (int)MQTT_PAYLOAD_LIMIT, (int)MQTT_TOPIC_LIMIT);
                return;
            }
            if (outgoing == MQTT_QUEUE_LIMIT) {   // full: the oldest message goes
                memmove(&outbox[0], &outbox[1], (outgoing - 1) * sizeof outbox[0]);
                outgoing--;
            }
            memcpy(outbox[outgoing].topic, topic.c_str(), topic.length() + 1);
            memcpy(outbox[outgoing].message, message.c_str(), message.length() + 1);
            outgoing++;
        }

        void start() {
            started = true;
            WiFi.persistent(false);   // keep the credentials out of the flash
            WiFi.mode(WIFI_STA);
            WiFi.begin(WIFI_SSID, WIFI_PASSWORD[0] != '\0' ? WIFI_PASSWORD : NULL);
            net.setTimeout(MQTT_CONNECT_TIMEOUT_MS);
            brokerFrom(MQTT_HOST);
            client.setServer(host, port);
            if (tls) {
                startTls();
            }
            client.setCallback(mqttArrived);
            client.setBufferSize(MQTT_PAYLOAD_LIMIT + MQTT_TOPIC_LIMIT + 16);
            client.setKeepAlive(MQTT_KEEPALIVE_S);
            client.setSocketTimeout(MQTT_SOCKET_TIMEOUT_S);
            retryAt = millis();
        }

        void connect() {
            serialStart();
            if (tls && !tlsReady()) {
                return;     // no clock yet, or nothing to trust: said once, asked again later
            }
            if (tls && !secure.connected()) {
                secure.stop();      // the last attempt's state goes, and with it its error
                // BearSSL checks a name against the certificate's DNS names only: a
                // broker given by its address gets its chain checked, not its name
                IPAddress address;
                bool open = address.fromString(host) ? secure.connect(address, port)
                                                     : secure.connect(host, port);
                if (!open) {
                    tlsFailed();
                    return;
                }
            }
            net.watch();
            bool ok = MQTT_USERNAME[0] != '\0'
                ? client.connect(MQTT_CLIENT_ID, MQTT_USERNAME,
                                 MQTT_PASSWORD[0] != '\0' ? MQTT_PASSWORD : NULL)
                : client.connect(MQTT_CLIENT_ID);
            if (!ok) {
                int state = client.state();
                uint32_t wait = waitBeforeRetry();
                unsigned long s = wait / 1000, tenths = wait % 1000 / 100;
                if (state >= MQTT_CONNECT_BAD_PROTOCOL && state <= MQTT_CONNECT_UNAUTHORIZED) {
                    Serial.printf("colc: MQTT: the broker %s:%u refused the connection: %s (state %d); retrying in %lu.%lu s\r\n",
                                  host, (unsigned)port, refusal(state), state, s, tenths);
                } else if (state == MQTT_CONNECTION_TIMEOUT && !tls && net.closedUnanswered) {
                    Serial.printf("colc: MQTT: the broker %s:%u closed the connection without answering: is it a TLS port (mqtts://, usually 8883)? (state %d); retrying in %lu.%lu s\r\n",
                                  host, (unsigned)port, state, s, tenths);
                } else if (state == MQTT_CONNECTION_TIMEOUT) {
                    Serial.printf("colc: MQTT: no answer from the broker %s:%u in time (state %d); retrying in %lu.%lu s\r\n",
                                  host, (unsigned)port, state, s, tenths);
                } else {
                    Serial.printf("colc: MQTT: cannot reach the broker %s:%u (state %d); retrying in %lu.%lu s\r\n",
                                  host, (unsigned)port, state, s, tenths);
                }
                return;
            }
            up = true;
            connectedAt = millis();
            for (uint16_t i = 0; i < topicCount; i++) {
                client.subscribe(topics[i]);
            }
            Serial.printf("colc: MQTT: connected to %s:%u%s as %s, subscribed to %u topics, sending %u kept messages\r\n",
                          host, (unsigned)port, tls ? " (TLS)" : "", MQTT_CLIENT_ID, (unsigned)topicCount, (unsigned)outgoing);
            uint16_t sent = 0;
            while (sent < outgoing && client.publish(outbox[sent].topic, outbox[sent].message)) {
                sent++;
            }
            memmove(&outbox[0], &outbox[sent], (outgoing - sent) * sizeof outbox[0]);
            outgoing -= sent;
        }

        // host, port and whether TLS from MQTT_HOST: a host name or address (then
        // MQTT_PORT, and MQTT_TLS), or mqtt://host[:port] or mqtts://host[:port]
        // (port 8883 unless given, or MQTT_PORT when that is not 1883), as the
        // Python robots read it; [v6 address] brackets are taken off.
        void brokerFrom(const char *url) {
            tls = MQTT_TLS;
            port = MQTT_PORT;
            if (strncmp(url, "mqtts://", 8) == 0) {
                url += 8;
                tls = true;
                port = MQTT_PORT == 1883 ? 8883 : MQTT_PORT;
            } else if (strncmp(url, "mqtt://", 7) == 0) {
                url += 7;
                tls = false;
            }
            size_t length = strnlen(url, sizeof host - 1);
            while (length > 0 && url[length - 1] == '/') {
                length--;
            }
            const char *colon = NULL;
            for (size_t i = 0; i < length; i++) {
                if (url[i] == ':') {
                    colon = url + i;
                }
            }
            bool number = colon != NULL && colon + 1 < url + length;
            for (const char *p = colon ? colon + 1 : url; number && p < url + length; p++) {
                number = *p >= '0' && *p <= '9';
            }
            if (number) {
                port = (uint16_t)strtoul(colon + 1, NULL, 10);
                length = colon - url;
            }
            if (length >= 2 && url[0] == '[' && url[length - 1] == ']') {
                url++;
                length -= 2;
            }
            memcpy(host, url, length);
            host[length] = '\0';
        }

        // What to trust and what to show, once: BearSSL parses the PEM text into
        // its own form (on the heap) when the lists are made.
        void startTls() {
            client.setClient(secure);
            secure.setTimeout(MQTT_CONNECT_TIMEOUT_MS);
            serialStart();
            if (MQTT_TLS_INSECURE) {
                secure.setInsecure();
                Serial.printf("colc: MQTT: TLS without checking the broker's certificate (MQTT_TLS_INSECURE)\r\n");
            } else if (MQTT_CA_FILE[0] != '\0') {
                static BearSSL::X509List anchors(MQTT_CA_FILE);
                secure.setTrustAnchors(&anchors);
                configTime(0, 0, NTP_SERVER);    // starts SNTP and returns
            }
            if (MQTT_CERT_FILE[0] != '\0' && MQTT_KEY_FILE[0] != '\0') {
                static BearSSL::X509List chain(MQTT_CERT_FILE);
                static BearSSL::PrivateKey key(MQTT_KEY_FILE);
                if (key.isEC()) {
                    // signing only: the CA's key type matters for static ECDH alone
                    secure.setClientECCert(&chain, &key, BR_KEYTYPE_SIGN, BR_KEYTYPE_EC);
                } else {
                    secure.setClientRSACert(&chain, &key);
                }
            } else if (MQTT_CERT_FILE[0] != '\0' || MQTT_KEY_FILE[0] != '\0') {
                Serial.printf("colc: MQTT: MQTT_CERT_FILE and MQTT_KEY_FILE go together; no client certificate is shown\r\n");
            }
        }

        // Whether a TLS attempt can be made now: something to trust (or the
        // insecure flag), and a clock that knows the date (a certificate's dates
        // cannot be checked in 1970).
        bool tlsReady() {
            if (MQTT_TLS_INSECURE) {
                return true;
            }
            if (MQTT_CA_FILE[0] == '\0') {
                if (!saidTls) {
                    Serial.printf("colc: MQTT: TLS needs MQTT_CA_FILE (the board has no authorities of its own) or MQTT_TLS_INSECURE=true; not connecting\r\n");
                    saidTls = true;
                }
                return false;
            }
            time_t now = time(NULL);
            if (now < CLOCK_SET) {
                if (!saidTls) {
                    Serial.printf("colc: MQTT: waiting for the clock (NTP from %s) to check the broker's certificate\r\n",
                                  NTP_SERVER);
                    saidTls = true;
                }
                return false;
            }
            secure.setX509Time(now);
            return true;
        }

        // A TLS connection that did not come up, said by BearSSL's error: the
        // certificate's problem, or none at all (the handshake ended, or the TCP
        // connection never opened: a plain connection, closed at once, tells which).
        void tlsFailed() {
            char why[80];
            int error = secure.getLastSSLError(why, sizeof why);
            uint32_t wait = waitBeforeRetry();
            unsigned long s = wait / 1000, tenths = wait % 1000 / 100;
            if (strncmp(why, "SSL received fatal alert", 24) == 0) {
                // the broker ended the handshake (error is then the alert's number)
                Serial.printf("colc: MQTT: the broker %s:%u refused the TLS handshake (alert %d: %s): does it want a client certificate (MQTT_CERT_FILE, MQTT_KEY_FILE)?; retrying in %lu.%lu s\r\n",
                              host, (unsigned)port, error, why, s, tenths);
            } else if (error == BR_ERR_X509_BAD_SERVER_NAME) {
                Serial.printf("colc: MQTT: the certificate of the broker %s:%u is not for that host name (BearSSL error %d: %s); retrying in %lu.%lu s\r\n",
                              host, (unsigned)port, error, why, s, tenths);
            } else if (error == BR_ERR_X509_EXPIRED) {
                Serial.printf("colc: MQTT: the certificate of the broker %s:%u has expired or is not valid yet (BearSSL error %d; the robot's clock says %lu); retrying in %lu.%lu s\r\n",
                              host, (unsigned)port, error, (unsigned long)time(NULL), s, tenths);
            } else if (error >= BR_ERR_X509_OK && error <= BR_ERR_X509_NOT_TRUSTED) {
                Serial.printf("colc: MQTT: the certificate of the broker %s:%u is not trusted (BearSSL error %d: %s; MQTT_CA_FILE names the authority that signed it); retrying in %lu.%lu s\r\n",
                              host, (unsigned)port, error, why, s, tenths);
            } else if (error == BR_ERR_OK || error == BR_ERR_IO || error == BR_ERR_UNSUPPORTED_VERSION ||
                       error == BR_ERR_BAD_VERSION || error == BR_ERR_BAD_LENGTH || error == BR_ERR_UNKNOWN_TYPE) {
                WiFiClient probe;
                probe.setTimeout(MQTT_CONNECT_TIMEOUT_MS);
                if (error == BR_ERR_OK && !probe.connect(host, port)) {
                    Serial.printf("colc: MQTT: cannot reach the broker %s:%u (state %d); retrying in %lu.%lu s\r\n",
                                  host, (unsigned)port, MQTT_CONNECT_FAILED, s, tenths);
                } else {
                    Serial.printf("colc: MQTT: the broker %s:%u did not answer the TLS handshake: is it a plain MQTT port (mqtt://, usually 1883)?; retrying in %lu.%lu s\r\n",
                                  host, (unsigned)port, s, tenths);
                }
                probe.stop();
            } else {
                Serial.printf("colc: MQTT: TLS with the broker %s:%u failed (BearSSL error %d: %s); retrying in %lu.%lu s\r\n",
                              host, (unsigned)port, error, why, s, tenths);
            }
        }

        // The wait before the next attempt, from now: MQTT_RETRY_MS doubled for
        // each failure in a row, at most MQTT_MAX_RETRY_MS, plus up to 10 % at
        // random (the ESP8266's random() reads its hardware generator).
        uint32_t waitBeforeRetry() {
            uint32_t wait = MQTT_RETRY_MS;
            for (uint16_t i = 0; i < failures && wait < (uint32_t)MQTT_MAX_RETRY_MS; i++) {
                wait *= 2;
            }
            if (wait > (uint32_t)MQTT_MAX_RETRY_MS) {
                wait = MQTT_MAX_RETRY_MS;
            }
            if (failures < 100) {
                failures++;
            }
            wait += (uint32_t)random((long)(wait / 10) + 1);
            retryAt = millis() + wait;
            return wait;
        }

        // What a CONNACK refusal (PubSubClient states 1..5) means.
        static const char *refusal(int state) {
            switch (state) {
            case MQTT_CONNECT_BAD_PROTOCOL: return "unacceptable protocol version";
            case MQTT_CONNECT_BAD_CLIENT_ID: return "client id rejected";
            case MQTT_CONNECT_UNAVAILABLE: return "server unavailable";
            case MQTT_CONNECT_BAD_CREDENTIALS: return "bad user name or password";
            default: return "not authorised";
            }
        }

        // Why the broker would refuse topic (a subscription filter when filter
        // is true) and drop the robot for it, or NULL when it is fine: the rules
        // of commonlang/mqtt_topics.py, which colc check applies to constant
        // topics, on the topic's bytes, and this robot's MQTT_TOPIC_LIMIT.
        static const char *topicProblem(const String &topic, bool filter) {
            const uint8_t *bytes = (const uint8_t *)topic.c_str();
            uint16_t length = topic.length() > 0xFFFF ? 0xFFFF : (uint16_t)topic.length();
            if (length == 0) {
                return "it is empty";
            }
            if (topic.length() > (unsigned)MQTT_TOPIC_LIMIT) {
                return "it is longer than the robot's MQTT_TOPIC_LIMIT";
            }
            for (uint16_t i = 0; i < length;) {
                bool valid;
                uint16_t step = utf8Step(bytes + i, length - i, &valid);
                if (!valid) {
                    return "it is not UTF-8";
                }
                uint32_t code = step == 1 ? bytes[i] : bytes[i] & (0x7F >> step);
                for (uint16_t k = 1; k < step; k++) {
                    code = (code << 6) | (bytes[i + k] & 0x3F);
                }
                if (code < 0x20 || (code >= 0x7F && code <= 0x9F)) {
                    return "it holds a control character";
                }
                if ((code >= 0xFDD0 && code <= 0xFDEF) || (code & 0xFFFE) == 0xFFFE) {
                    return "it holds a Unicode non-character";
                }
                i += step;
            }
            for (uint16_t start = 0; start <= length;) {
                uint16_t end = start;
                while (end < length && bytes[end] != '/') {
                    end++;
                }
                for (uint16_t k = start; k < end; k++) {
                    if (bytes[k] != '#' && bytes[k] != '+') {
                        continue;
                    }
                    if (!filter) {
                        return "it holds a wildcard (wildcards are for subscriptions only)";
                    }
                    if (bytes[k] == '#' && (end - start != 1 || end != length)) {
                        return "'#' must be a whole level, and the last one (as in 'a/#')";
                    }
                    if (bytes[k] == '+' && end - start != 1) {
                        return "'+' must be a whole level (as in 'a/+/b')";
                    }
                }
                start = end + 1;
            }
            return NULL;
        }

        // One note per refused topic: the last few are remembered (by a hash),
        // so a loop that keeps trying one does not flood Serial.
        void noteTopic(const char *call, const String &topic, const char *problem) {
            uint32_t hash = 2166136261u ^ (uint8_t)call[0];     // FNV-1a
            for (unsigned i = 0; i < topic.length(); i++) {
                hash = (hash ^ (uint8_t)topic.c_str()[i]) * 16777619u;
            }
            for (uint16_t i = 0; i < NOTED_TOPICS; i++) {
                if (noted[i] == hash) {
                    return;
                }
            }
            noted[notedNext] = hash;
            notedNext = (notedNext + 1) % NOTED_TOPICS;
            char shown[MQTT_TOPIC_LIMIT + 1];       // printable: a control byte shows as '?'
            unsigned n = 0;
            for (; n < topic.length() && n < (unsigned)MQTT_TOPIC_LIMIT; n++) {
                uint8_t b = (uint8_t)topic.c_str()[n];
                shown[n] = b < 0x20 || b == 0x7F ? '?' : (char)b;
            }
            shown[n] = '\0';
            serialStart();
            Serial.printf("colc: MQTT: ignored %s(\"%s%s\"): %s\r\n", call, shown,
                          topic.length() > n ? "..." : "", problem);
        }

        bool wanted(const char *topic) {
            for (uint16_t i = 0; i < topicCount; i++) {
                if (topicMatches(topics[i], topic)) {
                    return true;
                }
            }
            return false;
        }

        // MQTT 3.1.1 section 4.7: '+' matches one level, a final '#' all the
        // levels below (and the parent: "a/#" matches "a"); topics starting with
        // '$' match no filter that starts with a wildcard.
        static bool topicMatches(const char *filter, const char *topic) {
            if (topic[0] == '$' && (filter[0] == '+' || filter[0] == '#')) {
                return false;
            }
            for (;;) {
                if (filter[0] == '#') {
                    return true;
                }
                if (filter[0] == '+') {
                    filter++;
                    while (*topic != '\0' && *topic != '/') {
                        topic++;
                    }
                } else {
                    while (*filter != '\0' && *filter != '/') {
                        if (*filter != *topic) {
                            return false;
                        }
                        filter++;
                        topic++;
                    }
                    if (*topic != '\0' && *topic != '/') {
                        return false;
                    }
                }
                if (*filter == '\0') {
                    return *topic == '\0';
                }
                if (*topic == '\0') {
                    return filter[1] == '#' && filter[2] == '\0';
                }
                filter++;
                topic++;
            }
        }

        // The length of the UTF-8 sequence at p (n bytes left) and whether it is
        // valid; an invalid one is its longest start of a valid sequence, at
        // least one byte (Unicode's "maximal subpart", which Python follows).
        static uint16_t utf8Step(const uint8_t *p, uint16_t n, bool *valid) {
            uint8_t lead = p[0];
            uint8_t low = 0x80, high = 0xBF, need;
            *valid = false;
            if (lead < 0x80) {
                *valid = true;
                return 1;
            } else if (lead >= 0xC2 && lead <= 0xDF) {
                need = 1;
            } else if (lead >= 0xE0 && lead <= 0xEF) {
                need = 2;
                low = lead == 0xE0 ? 0xA0 : 0x80;
                high = lead == 0xED ? 0x9F : 0xBF;
            } else if (lead >= 0xF0 && lead <= 0xF4) {
                need = 3;
                low = lead == 0xF0 ? 0x90 : 0x80;
                high = lead == 0xF4 ? 0x8F : 0xBF;
            } else {
                return 1;
            }
            uint16_t k = 1;
            for (; k <= need; k++) {
                if (k >= n || p[k] < low || p[k] > high) {
                    return k;
                }
                low = 0x80;
                high = 0xBF;
            }
            *valid = true;
            return k;
        }

        // Whether a payload is the text: read as UTF-8 with each invalid sequence
        // replaced by U+FFFD, as the EV3 robots read theirs, so that a script
        // behaves the same on both.
        static bool sameText(const Message &m, const char *text, size_t textLength) {
            static const uint8_t replacement[3] = {0xEF, 0xBF, 0xBD};
            size_t at = 0;
            for (uint16_t i = 0; i < m.length;) {
                bool valid;
                uint16_t step = utf8Step(m.bytes + i, m.length - i, &valid);
                const uint8_t *piece = valid ? m.bytes + i : replacement;
                size_t pieceLength = valid ? step : sizeof replacement;
                if (at + pieceLength > textLength || memcmp(text + at, piece, pieceLength) != 0) {
                    return false;
                }
                at += pieceLength;
                i += step;
            }
            return at == textLength;
        }

        WatchedClient net;
        BearSSL::WiFiClientSecure secure;
        PubSubClient client;
        char host[254];                // from MQTT_HOST (brokerFrom)
        uint16_t port = 1883;
        bool tls = false;
        bool saidTls = false;
        static const time_t CLOCK_SET = 1700000000;   // November 2023: the clock was set
        bool started = false;
        bool up = false;
        bool saidNoWifi = false;
        bool saidTooLong = false;
        uint32_t retryAt = 0;
        uint32_t connectedAt = 0;
        uint16_t failures = 0;         // attempts or connections failed in a row
        static const uint32_t STEADY_MS = 10000;
        static const uint16_t NOTED_TOPICS = 8;
        uint32_t noted[NOTED_TOPICS] = {0};
        uint16_t notedNext = 0;
        char topics[MQTT_TOPICS][MQTT_TOPIC_LIMIT + 1];
        uint16_t topicCount = 0;
        Message queue[MQTT_QUEUE_LIMIT];
        uint16_t queued = 0;
        Outgoing outbox[MQTT_QUEUE_LIMIT];
        uint16_t outgoing = 0;
    };

    MqttLink mqttLink;

    void mqttArrived(char *topic, uint8_t *payload, unsigned int length) {
        mqttLink.arrive(topic, payload, length);
    }
  ]]></helper>

  <metamethod name="ReadSensors">
    <doc>Nothing to do on this robot: the whiskers are read when Touching*() asks.</doc>
    <body></body>
  </metamethod>

  <metamethod name="Touching" returns="boolean">
    <doc>True when either whisker is pressed.</doc>
    <body>return pressed(LEFT_WHISKER_PIN) || pressed(RIGHT_WHISKER_PIN);</body>
  </metamethod>

  <metamethod name="TouchingBoth" returns="boolean">
    <doc>True when both whiskers are pressed.</doc>
    <body>return pressed(LEFT_WHISKER_PIN) &amp;&amp; pressed(RIGHT_WHISKER_PIN);</body>
  </metamethod>

  <metamethod name="TouchingLeft" returns="boolean">
    <doc>True when the left whisker is pressed.</doc>
    <body>return pressed(LEFT_WHISKER_PIN);</body>
  </metamethod>

  <metamethod name="TouchingRight" returns="boolean">
    <doc>True when the right whisker is pressed.</doc>
    <body>return pressed(RIGHT_WHISKER_PIN);</body>
  </metamethod>

  <metamethod name="MoveForward">
    <doc>Drive forward for time milliseconds.</doc>
    <param name="time" type="int"/>
    <body>driveFor(SERVO_STOP_US + SERVO_SPEED_US, SERVO_STOP_US - SERVO_SPEED_US, time);</body>
  </metamethod>

  <metamethod name="MoveBackward">
    <doc>Drive backward for time milliseconds.</doc>
    <param name="time" type="int"/>
    <body>driveFor(SERVO_STOP_US - SERVO_SPEED_US, SERVO_STOP_US + SERVO_SPEED_US, time);</body>
  </metamethod>

  <metamethod name="TurnLeft">
    <doc>Pivot left (counter-clockwise) on the spot by about degrees degrees.</doc>
    <param name="degrees" type="int"/>
    <body>driveFor(SERVO_STOP_US - SERVO_SPEED_US, SERVO_STOP_US - SERVO_SPEED_US, degrees * TURN_MS_PER_DEGREE);</body>
  </metamethod>

  <metamethod name="TurnRight">
    <doc>Pivot right (clockwise) on the spot by about degrees degrees.</doc>
    <param name="degrees" type="int"/>
    <body>driveFor(SERVO_STOP_US + SERVO_SPEED_US, SERVO_STOP_US + SERVO_SPEED_US, degrees * TURN_MS_PER_DEGREE);</body>
  </metamethod>

  <metamethod name="Idle">
    <doc>Stand still, wheels held at stop, for time milliseconds.</doc>
    <param name="time" type="int"/>
    <body>driveFor(SERVO_STOP_US, SERVO_STOP_US, time);</body>
  </metamethod>

  <metamethod name="Delay">
    <doc>Wait time milliseconds without driving the servos.</doc>
    <param name="time" type="int"/>
    <body><![CDATA[
      if (time > 0) {
          delay(time);
      }
    ]]></body>
  </metamethod>

  <metamethod name="LightOn">
    <doc>Switch the LED on.</doc>
    <body><![CDATA[
      pinMode(LED_PIN, OUTPUT);
      digitalWrite(LED_PIN, HIGH);
    ]]></body>
  </metamethod>

  <metamethod name="LightOff">
    <doc>Switch the LED off.</doc>
    <body><![CDATA[
      pinMode(LED_PIN, OUTPUT);
      digitalWrite(LED_PIN, LOW);
    ]]></body>
  </metamethod>

  <metamethod name="StartConnection">
    <doc>Join the WiFi network and connect to the MQTT broker when not connected (with backoff, subscribing again to every topic) and handle network traffic; call it on every loop.</doc>
    <body>mqttLink.service();</body>
  </metamethod>

  <metamethod name="Subscribe">
    <doc>Receive the messages published on topic (MQTT wildcards allowed, at most MQTT_TOPICS topics); subscribing twice is harmless.</doc>
    <param name="topic" type="string" role="mqtt-filter" max-length="MQTT_TOPIC_LIMIT"/>
    <body>mqttLink.subscribe(topic);</body>
  </metamethod>

  <metamethod name="Publish">
    <doc>Publish message on topic (kept until the connection is up when it is not, at most MQTT_QUEUE_LIMIT messages).</doc>
    <param name="topic" type="string" role="mqtt-topic" max-length="MQTT_TOPIC_LIMIT"/>
    <param name="message" type="string"/>
    <body>mqttLink.publish(topic, message);</body>
  </metamethod>

  <metamethod name="ReceivedMessage" returns="boolean">
    <doc>True when message has arrived on a subscribed topic; takes exactly one such message from the queue.</doc>
    <param name="message" type="string"/>
    <body>return mqttLink.take(message);</body>
  </metamethod>

  <metamethod name="Log">
    <doc>Send a line of text over the USB serial port (SERIAL_BAUD baud).</doc>
    <param name="text" type="string"/>
    <body><![CDATA[
      serialStart();
      Serial.println(text);
    ]]></body>
  </metamethod>
</robot-kind>
