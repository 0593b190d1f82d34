# common/net: the framed TCP session for servers and the blocking client with deadlines.
gs_library(net SOURCES framed_session.cpp blocking_client.cpp
  DEPS gs::proto Boost::headers Threads::Threads)
