#pragma once
// DDS Security's files, checked before Fast DDS sees them. Fast DDS reports a
// missing file, an expired certificate, a certificate from another CA or a
// permissions document for another subject only as "cannot create
// participant"; this says which file is wrong and how.
#include <fastdds/rtps/attributes/PropertyPolicy.h>

namespace uavplan::dds {

/// Does nothing for a participant without DDS Security. Else checks that
/// every file the properties name exists, that the identity certificate is
/// valid now and signed by the identity CA, that the private key is its own,
/// that governance and permissions are signed by the permissions CA, and that
/// the permissions grant the certificate's subject. Throws DdsError naming
/// the file and the fault.
void check_security_files(const eprosima::fastrtps::rtps::PropertyPolicy& properties);

/// True when the properties turn DDS Security on.
bool has_security(const eprosima::fastrtps::rtps::PropertyPolicy& properties);

}  // namespace uavplan::dds
