<?xml version="1.0" encoding="UTF-8" ?>
<!--
  dds_profile "secure": DDS Security on Fast DDS's built-in transports. Authentication by
  certificates (PKI-DH), access control by signed governance and permissions documents, and
  encryption (AES-GCM-GMAC), all made by deploy/security/make-credentials.sh DIR. Every command
  and service then runs with
      PURSUIT_DDS_PROFILE=secure PURSUIT_SECURITY_DIR=DIR
  and authenticates as the identity named after its participant (DIR/pursuit-simulator/...);
  PURSUIT_IDENTITY overrides the name. Participants without credentials are not let in: they
  see no endpoint of a secure participant, and nothing they publish reaches one.
-->
<dds xmlns="http://www.eprosima.com/XMLSchemas/fastRTPS_Profiles">
  <profiles>
    <participant profile_name="pursuit">
      <rtps>
        <propertiesPolicy>
          <properties>
            <property><name>dds.sec.auth.plugin</name><value>builtin.PKI-DH</value></property>
            <property>
              <name>dds.sec.auth.builtin.PKI-DH.identity_ca</name>
              <value>file://${PURSUIT_SECURITY_DIR}/ca.pem</value>
            </property>
            <property>
              <name>dds.sec.auth.builtin.PKI-DH.identity_certificate</name>
              <value>file://${PURSUIT_SECURITY_DIR}/${PURSUIT_IDENTITY}/cert.pem</value>
            </property>
            <property>
              <name>dds.sec.auth.builtin.PKI-DH.private_key</name>
              <value>file://${PURSUIT_SECURITY_DIR}/${PURSUIT_IDENTITY}/key.pem</value>
            </property>
            <property>
              <name>dds.sec.access.plugin</name><value>builtin.Access-Permissions</value>
            </property>
            <property>
              <name>dds.sec.access.builtin.Access-Permissions.permissions_ca</name>
              <value>file://${PURSUIT_SECURITY_DIR}/ca.pem</value>
            </property>
            <property>
              <name>dds.sec.access.builtin.Access-Permissions.governance</name>
              <value>file://${PURSUIT_SECURITY_DIR}/governance.p7s</value>
            </property>
            <property>
              <name>dds.sec.access.builtin.Access-Permissions.permissions</name>
              <value>file://${PURSUIT_SECURITY_DIR}/permissions.p7s</value>
            </property>
            <property><name>dds.sec.crypto.plugin</name><value>builtin.AES-GCM-GMAC</value></property>
          </properties>
        </propertiesPolicy>
      </rtps>
    </participant>
  </profiles>
</dds>
