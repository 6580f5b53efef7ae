# header.frame_id = map
Header header
SimPerson[] people
